#!/usr/bin/env bash
# The main job on a fresh machine: bootstrap the venv, then
#   1. the paper's Monte Carlo study (config/study_paper.yaml: 14 laws x 5 trajectories x 3
#      scenarios x 8 trials, mppi and nmpc 1 trial: 1470 runs): prints Table 1 beside the paper's,
#      writes results/paper/ (per-run metrics, summary, breakdowns, paired comparisons,
#      Figures 1-3, study.rrd, the config and versions used);
#   2. the realistic-plant study (config/study_realistic.yaml, protocol v3: the five plant scenarios
#      for every law): prints Table 2 beside Table 1, writes results/realistic/;
#   3. one closed loop over ROS 2 (reference, controller, kinematic_sim and the MCAP recorder as
#      separate processes, lock-step, DDS on loopback): prints the ROS run's, the core simulation's
#      and the recorded bag's metrics side by side; the bag is results/ros_run/.
# Extra arguments go to both studies (e.g. --trials 100 --workers 2).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
source scripts/bootstrap.sh
source scripts/env.sh
export MPLBACKEND=Agg
python -m pkblc_ros.cli.study run config/study_paper.yaml --out results/paper "$@"
echo
python -m pkblc_ros.cli.study run config/study_realistic.yaml --out results/realistic "$@"
echo
rm -rf results/ros_run    # generated output of the previous run (the recorder refuses to overwrite)
python -m pkblc_ros.cli.bringup --law pkblc --trajectory figure_eight --scenario noise_slip \
  --mode lockstep --seed 0 --trial 0 --record results/ros_run

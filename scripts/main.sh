#!/usr/bin/env bash
# The main job on a fresh machine: bootstrap the venv, then run it.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
source scripts/bootstrap.sh
source scripts/env.sh
export MPLBACKEND=Agg
mkdir -p results
python -m pkblc_ros.cli.sim --law pkblc --trajectory figure_eight --scenario noise_slip \
  --plot results/pkblc_figure_eight_noise_slip.png "$@"

#!/usr/bin/env bash
# Regenerate every published study figure from the frozen gains, in order, with one command:
#   1. the paper study (config/study_paper.yaml) -> results/paper, docs/study.md (Table 1);
#   2. the realistic-plant study (config/study_realistic.yaml) -> results/realistic,
#      docs/realistic.md (Table 2 beside the Table 1 just written);
#   3. the delay and lag sweeps -> results/sweep and the sweep section of docs/realistic.md
#      (Figures 4-5, delay margins, with and without the delay predictor);
#   4. README.md's Table 1 and Table 2 blocks, copied from the two pages (tests check they match).
# Run it after re-tuning (`pkblc-study tune`); extra arguments go to both studies.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
source scripts/bootstrap.sh
export MPLBACKEND=Agg
python -m pkblc_ros.cli.study run config/study_paper.yaml --out results/paper --docs docs/study.md "$@"
python -m pkblc_ros.cli.study run config/study_realistic.yaml --out results/realistic \
  --docs docs/realistic.md "$@"
python -m pkblc_ros.cli.study sweep config/study_realistic.yaml --out results/sweep \
  --docs docs/realistic.md
python -m pkblc_ros.study.readme README.md

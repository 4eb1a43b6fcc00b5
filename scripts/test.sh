#!/usr/bin/env bash
# The whole test suite on a fresh machine: bootstrap the venv, then pytest. Extra args go to pytest.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
source scripts/bootstrap.sh
source scripts/env.sh
export ROS_PYTHON_CHECK_FIELDS=1
export MPLBACKEND=Agg
python -m pytest -q -p no:cacheprovider "$@"

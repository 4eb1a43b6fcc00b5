#!/usr/bin/env bash
# Create (or reuse) the project's venv and install the pinned dependencies and the package itself
# (editable). Idempotent: a stamp of requirements.txt + setup.py skips pip when nothing changed.
#   PYTHON=python3.12 scripts/test.sh   -> a separate venv, .venv-3.12
# Source it: it exports VENV and puts the venv first on PATH.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PY="${PYTHON:-python3}"
PYVER="$("$PY" -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null)" || PYVER=''
if [ -z "$PYVER" ]; then
  echo "bootstrap: cannot run '$PY' (PYTHON must name a Python 3.11 or 3.12 interpreter)" >&2
  exit 1
fi
VENV="${PKBLC_VENV:-$ROOT/.venv-$PYVER}"
want="$(cat "$ROOT/requirements.txt" "$ROOT/setup.py" "$ROOT/setup.cfg" | sha256sum | cut -d' ' -f1)"
if [ ! -x "$VENV/bin/python" ]; then
  echo "bootstrap: creating $VENV with $PY ($PYVER)" >&2
  "$PY" -m venv "$VENV"
fi
if [ "$(cat "$VENV/.pkblc-stamp" 2>/dev/null || true)" != "$want" ]; then
  echo "bootstrap: installing pinned dependencies into $VENV (first run takes a few minutes)" >&2
  log="$VENV/pip-install.log"
  pipi() { "$VENV/bin/python" -m pip install --disable-pip-version-check "$@" >>"$log" 2>&1 \
             || { tail -n 40 "$log" >&2; echo "bootstrap: pip install failed (log: $log)" >&2; exit 1; }; }
  : > "$log"
  pipi 'pip>=24' 'setuptools>=69,<80' wheel
  pipi -r "$ROOT/requirements.txt"
  pipi --no-deps --no-build-isolation -e "$ROOT"
  echo "$want" > "$VENV/.pkblc-stamp"
fi
export VENV
export PATH="$VENV/bin:$PATH"

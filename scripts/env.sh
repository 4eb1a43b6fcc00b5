#!/usr/bin/env bash
# DDS stays on loopback and on a domain of its own unless the caller says otherwise.
# A real robot on a LAN overrides both before starting the nodes, e.g.
#   export ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET ROS_DOMAIN_ID=7
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
if [ -z "${ROS_DOMAIN_ID:-}" ]; then
  # a per-run domain (1..100) so parallel runs on one machine do not cross-talk
  ROS_DOMAIN_ID=$(( ( $$ + $(date +%N | sed 's/^0*//;s/^$/0/') ) % 100 + 1 ))
  export ROS_DOMAIN_ID
fi
export ROS_PYTHON_CHECK_FIELDS="${ROS_PYTHON_CHECK_FIELDS:-1}"
export PYTHONDONTWRITEBYTECODE=1
# Small dense solves (LQR's DARE) are 20x slower with OpenBLAS threads fighting on a busy 2-core box.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}" OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"

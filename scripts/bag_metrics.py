#!/usr/bin/env python3
"""Thin wrapper: ``scripts/bag_metrics.py BAG... [options]`` = ``pkblc-bag metrics BAG...``."""
from __future__ import annotations

import sys

from pkblc_ros.cli.bag import main

if __name__ == '__main__':
    sys.exit(main(['metrics', *sys.argv[1:]]))

#!/usr/bin/env bash
# The accuracy table of every mapper over whole runs on large simulated buildings: see
# slam_accuracy_all.py (this wrapper passes its arguments on).
# usage: tests/bench/slam_accuracy_all.sh [--build DIR] [--out DIR] [--quick] [--markdown FILE] ...
exec python3 "$(dirname "$0")/slam_accuracy_all.py" "$@"

#!/usr/bin/env bash
# Accuracy of the mappers on simulated runs with ground truth, scored with the Kuemmerle relations
# metric (../shared/tools/slam_score.py, relations 1 s apart). Prints one row per run.
# usage: tests/bench/slam_accuracy.sh [BUILD_DIR] [OUT_DIR]   (takes a few minutes)
# LIDARMAP_MAP_OPTIONS=FILE.yaml maps with those Hector options instead of the defaults.
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$here/build}
out=${2:-/tmp/lidarmap-accuracy}
cli=$build/app/lidarmap-cli
score=$here/../shared/tools/slam_score.py
maps=$here/../shared/data/maps
mkdir -p "$out"
runs=(
  "lab 50 0.5" "lab 25 0.25" "room 50 0.5" "corridor 50 0.5" "corridor 25 0.25"
  "$maps/turtlebot3_navigation2_map/map.yaml 50 0.5" "$maps/turtlebot3_navigation2_map/map.yaml 25 0.25"
  "$maps/nav2_depot/depot.yaml 50 0.5" "$maps/nav2_depot/depot.yaml 25 0.25"
  "$maps/nav2_warehouse/warehouse.yaml 50 0.5" "$maps/nav2_warehouse/warehouse.yaml 25 0.25"
)
printf "%-34s %5s %6s %8s %10s %10s %9s %9s\n" world hz scans minutes trans_mm trans_max_mm rot_deg scans_s
for r in "${runs[@]}"; do
  set -- $r
  world=$1 hz=$2 res=$3
  name=$(basename "$world" .yaml)_$hz
  bag=$out/$name.bag
  [ -f "$bag" ] || "$cli" simulate --world "$world" --freq "$hz" --res "$res" --no-telegrams --out "$bag" > /dev/null
  "$cli" truth --input "$bag" --relations "$out/$name.rel" --kinds consecutive > /dev/null
  result=$("$cli" map --input "$bag" ${LIDARMAP_MAP_OPTIONS:+--options "$LIDARMAP_MAP_OPTIONS"} --trajectory "$out/$name.traj" --map "$out/$name.yaml")
  s=$(python3 "$score" "$out/$name.traj" "$out/$name.rel" --json)
  python3 - "$name" "$hz" "$result" "$s" <<'PY'
import json, sys, re
name, hz, result, s = sys.argv[1], sys.argv[2], sys.argv[3], json.loads(sys.argv[4])
f = dict(kv.split("=") for kv in result.split()[1:])
t = s["trans_abs_m"]; r = s["rot_abs_deg"]
dur = float(f["scans"]) / float(hz) / 60
print("%-34s %5s %6s %8.1f %10.1f %10.1f %9.3f %9s" % (name, hz, f["scans"], dur, t["mean"] * 1000,
      s.get("trans_max_m", 0) * 1000 if "trans_max_m" in s else float("nan"), r["mean"], f["scans_per_s"]))
PY
done

#!/usr/bin/env bash
# Accuracy of every estimator on the same simulated runs with wheel odometry and slip: raw wheel
# odometry, laser odometry alone (--mapper odometry), the particle filter as the program runs it
# (--mapper rbpf: laser odometry on top of the wheel odometry), the particle filter on the bare
# wheel odometry (--odometry-source wheel) and Hector, scored with ../shared/tools/slam_score.py
# (Kuemmerle relations 1 s and 20 s apart, mean translational error in mm). Worlds: the lab and
# the real floor plans of ../shared/data/maps, each at the default slip (0.02: ~2 m of drift
# after 300 s) and at --odom-slip 0.1 (~10 m).
# usage: tests/bench/slam_accuracy_all.sh [BUILD_DIR] [OUT_DIR] [DURATION_S]   (takes minutes)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$here/build}
out=${2:-/tmp/lidarmap-accuracy-all}
duration=${3:-300}
cli=$build/app/lidarmap-cli
score=$here/../shared/tools/slam_score.py
maps=$here/../shared/data/maps
mkdir -p "$out"
worlds=(lab "$maps/turtlebot3_navigation2_map/map.yaml" "$maps/nav2_depot/depot.yaml"
        "$maps/nav2_warehouse/warehouse.yaml")
mm() {  # mean translational error (mm) of trajectory $1 against relations $2
  python3 "$score" "$1" "$2" --json |
    python3 -c 'import json, sys; print("%.1f" % (json.load(sys.stdin)["trans_abs_m"]["mean"] * 1000))'
}
printf "%-26s %5s %6s | %-12s %-11s %-11s %-11s %-11s  (mean trans. error mm, 1-s / 20-s relations)\n" \
  world slip dur_s wheel laser_odo rbpf rbpf_wheel hector
for world in "${worlds[@]}"; do
  for slip in 0.02 0.1; do
    label=$(basename "$world" .yaml)
    [ "$label" = map ] && label=$(basename "$(dirname "$world")")  # turtlebot3_navigation2_map
    name=${label}_$slip
    bag=$out/$name.bag
    [ -f "$bag" ] || "$cli" simulate --world "$world" --duration "$duration" --odom-slip "$slip" \
      --no-telegrams --out "$bag" > /dev/null
    "$cli" truth --input "$bag" --relations "$out/$name.rel1" --step 1 --kinds consecutive > /dev/null
    "$cli" truth --input "$bag" --relations "$out/$name.rel20" --step 20 --kinds consecutive > /dev/null
    "$cli" truth --input "$bag" --odometry --trajectory "$out/$name.wheel.txt" > /dev/null
    "$cli" map --input "$bag" --mapper odometry --trajectory "$out/$name.odo.txt" > /dev/null
    "$cli" map --input "$bag" --mapper rbpf --trajectory "$out/$name.rbpf.txt" \
      --map "$out/$name.rbpf.yaml" > "$out/$name.rbpf.result"
    "$cli" map --input "$bag" --mapper rbpf --odometry-source wheel \
      --trajectory "$out/$name.rbpfw.txt" > "$out/$name.rbpfw.result"
    "$cli" map --input "$bag" --mapper hector --trajectory "$out/$name.hector.txt" > /dev/null
    row=""
    for est in wheel odo rbpf rbpfw hector; do
      row="$row $(printf "%-11s" "$(mm "$out/$name.$est.txt" "$out/$name.rel1")/$(mm "$out/$name.$est.txt" "$out/$name.rel20")")"
    done
    printf "%-26s %5s %6s |%s\n" "$label" "$slip" "$duration" "$row"
  done
done

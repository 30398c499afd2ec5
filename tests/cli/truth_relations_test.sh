#!/usr/bin/env bash
# lidarmap-cli truth --relations and compare on a simulated lab run of 70 s (it comes back to the
# south lane after ~50 s): the files of each kind and of all of them, '--kinds consecutive' as the
# relations of earlier versions, random pairs per seed, revisits within the radius and the gap,
# and compare's figures as slam_score.py computes them from the files.
# usage: truth_relations_test.sh LIDARMAP_CLI SLAM_SCORE_PY   (exit 77: skipped, no python3)
set -euo pipefail
cli=$1
score=$2
command -v python3 > /dev/null && [ -f "$score" ] || { echo "python3 or $score missing"; exit 77; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
fail() { echo "FAIL: $*"; exit 1; }
lines() { grep -c . "$1" || true; }

"$cli" simulate --world lab --duration 70 --seed 5 --no-telegrams --out lab.bag > /dev/null
"$cli" truth --input lab.bag --trajectory gt.txt --relations all.rel > out.txt
cat out.txt
grep -q "^wrote 70 consecutive relations 1.00 s apart to all.consecutive.rel$" out.txt || fail "consecutive line"
grep -q "^wrote 70 random relations .* to all.random.rel$" out.txt || fail "random line"
grep -q "^wrote 70 revisit relations (within 1.00 m, more than 30.0 s apart: .* candidate pairs at .* places) to all.revisit.rel$" out.txt ||
  fail "revisit line"
grep -q "^wrote 210 relations to all.rel$" out.txt || fail "all line"
for k in consecutive random revisit; do [ "$(lines all.$k.rel)" = 70 ] || fail "all.$k.rel lines"; done
cat all.consecutive.rel all.random.rel all.revisit.rel | cmp - all.rel || fail "all.rel is not the kinds in order"

# '--kinds consecutive' (and only --step, as the bench scripts call it) gives the consecutive file.
"$cli" truth --input lab.bag --relations old.rel --kinds consecutive > out.txt
cmp old.rel all.consecutive.rel || fail "--kinds consecutive differs from all.consecutive.rel"
[ ! -e old.random.rel ] || fail "--kinds consecutive wrote random relations"
"$cli" truth --input lab.bag --relations step20.rel --step 20 --kinds consecutive > /dev/null
[ "$(lines step20.rel)" = 3 ] || fail "--step 20: $(lines step20.rel) relations"
# An output without an extension: the kind is appended.
"$cli" truth --input lab.bag --relations plain --kinds random,revisit > /dev/null
[ -s plain ] && [ -s plain.random ] && [ -s plain.revisit ] && [ ! -e plain.consecutive ] ||
  fail "plain, plain.random, plain.revisit"

# Random pairs: the same for a seed, others for another; --random N of them.
"$cli" truth --input lab.bag --relations s3.rel --kinds random --random 25 --seed 3 > /dev/null
"$cli" truth --input lab.bag --relations s3b.rel --kinds random --random 25 --seed 3 > /dev/null
"$cli" truth --input lab.bag --relations s4.rel --kinds random --random 25 --seed 4 > /dev/null
[ "$(lines s3.rel)" = 25 ] || fail "--random 25"
cmp s3.rel s3b.rel || fail "seed 3 twice differs"
! cmp -s s3.rel s4.rel || fail "seeds 3 and 4 give the same pairs"

# Revisits: true positions within --revisit-radius, stamps more than --revisit-min-gap apart.
"$cli" truth --input lab.bag --relations tight.rel --kinds revisit --revisit-radius 0.5 --revisit-min-gap 40 > /dev/null
python3 - gt.txt all.revisit.rel 1.0 30 tight.rel 0.5 40 <<'PY' || fail "revisit radius / gap"
import math, sys
gt = {}
for line in open(sys.argv[1]):
    t, x, y, _ = line.split()
    gt[t] = (float(x), float(y))
args = sys.argv[2:]
for path, radius, gap in zip(args[0::3], args[1::3], args[2::3]):
    n = 0
    for line in open(path):
        t1, t2 = line.split()[:2]
        (x1, y1), (x2, y2) = gt[t1], gt[t2]
        assert math.hypot(x2 - x1, y2 - y1) <= float(radius) + 1e-6, line
        assert float(t2) - float(t1) > float(gap), line
        n += 1
    assert n > 0, path
    print("%s: %d revisits within %s m, more than %s s apart" % (path, n, radius, gap))
PY

# A run that never comes back (20 s) has no revisit: an empty file, and it says why.
"$cli" simulate --world lab --duration 20 --seed 5 --no-telegrams --out short.bag > /dev/null
"$cli" truth --input short.bag --relations short.rel > out.txt
grep -q "^wrote 0 revisit relations .*the run never comes back to a place) to short.revisit.rel$" out.txt ||
  fail "no revisit message: $(cat out.txt)"
[ -e short.revisit.rel ] && [ ! -s short.revisit.rel ] || fail "short.revisit.rel not empty"

# Bad kinds are usage errors (exit 2).
set +e
"$cli" truth --input lab.bag --relations x.rel --kinds consecutive,loop 2> err.txt
rc=$?
set -e
[ $rc = 2 ] && grep -q "unknown relation kind 'loop'" err.txt || fail "--kinds loop: rc $rc"

# compare: each kind's figure is slam_score.py's on the file it writes.
"$cli" compare --input lab.bag --out cmp > out.txt
grep "vs ground truth" out.txt
result=$(grep '^RESULT ' out.txt)
for side in a b; do
  for kind in consecutive random revisit all; do
    key=${side}_${kind}_trans_mean_m
    [ $kind = consecutive ] && key=${side}_trans_mean_m
    file=cmp/relations.$kind.txt
    [ $kind = all ] && file=cmp/relations.txt
    got=$(echo "$result" | tr ' ' '\n' | sed -n "s/^$key=//p")
    want=$(python3 "$score" "cmp/trajectory_$side.txt" "$file" --json |
      python3 -c 'import json, sys; print("%.6f" % json.load(sys.stdin)["trans_abs_m"]["mean"])')
    python3 -c "import sys; sys.exit(abs($got - $want) > 2e-6)" ||
      fail "$key=$got, slam_score.py $want"
    echo "$key=$got slam_score.py $want"
  done
done
grep -q "^  vs ground truth, revisit: 70/70 relations" out.txt || fail "compare's revisit line"
echo PASS

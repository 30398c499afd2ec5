#!/usr/bin/env python3
"""Accuracy of every mapper over whole runs on large simulated buildings.

Simulates long exploration runs (8-15 minutes, 25 and 50 Hz, with and without walking people,
returning to the start several times) in large worlds, maps each with every mapper, and scores
the trajectories with ../shared/tools/slam_score.py against three kinds of Kuemmerle relations
that `lidarmap-cli truth` writes: consecutive (poses 1 s apart), random (pairs drawn over the whole
run) and revisit (poses within 1 m of each other, more than 30 s apart). Prints one table: mean
translational error per kind and over all relations, the worst relation, the path length against
the truth, and scans per second.

usage: tests/bench/slam_accuracy_all.py [--build DIR] [--out DIR] [--quick] [--jobs N]
                                        [--runs NAME,...] [--mappers NAME,...] [--markdown FILE]

Simulated bags are kept in --out and reused (delete them after changing the simulator).
The scans/s column is measured with --jobs runs sharing the machine: see the benchmarks for
speed. Needs only the Python 3 standard library.
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
MAPS = os.path.join(SHARED, "data", "maps")
SCORE = os.path.join(SHARED, "tools", "slam_score.py")

# name, world, Hz, angular step (deg), duration (s), people, returns to the start
RUNS = [
    ("office_50", "office", 50, 0.5, 720, 0, 3),
    ("office_25q", "office", 25, 0.25, 720, 0, 3),
    ("office_50_people", "office", 50, 0.5, 720, 4, 3),
    ("loop_50", "loop", 50, 0.5, None, 0, None),
    ("loop_25q", "loop", 25, 0.25, None, 0, None),
    ("house_50_people", os.path.join(MAPS, "aws_small_house", "map.yaml"), 50, 0.5, 600, 2, 3),
    ("bookstore_25q", os.path.join(MAPS, "aws_bookstore", "map.yaml"), 25, 0.25, 600, 0, 3),
    ("warehouse_50_people", os.path.join(MAPS, "nav2_warehouse", "warehouse.yaml"), 50, 0.5, 720, 4, 3),
    ("depot_50", os.path.join(MAPS, "nav2_depot", "depot.yaml"), 50, 0.5, 600, 0, 3),
    ("depot_25q", os.path.join(MAPS, "nav2_depot", "depot.yaml"), 25, 0.25, 600, 0, 3),
]
QUICK = ["office_50", "loop_50", "house_50_people"]
QUICK_DURATION = 300  # s, the --quick runs' length (the loop keeps its laps)

# name: how the trajectory is made ("truth --odometry" for the raw wheels, else `map` arguments)
MAPPERS = [
    ("wheel", None),
    ("odometry", ["--mapper", "odometry"]),
    ("rbpf", ["--mapper", "rbpf"]),
    ("rbpf_wheel", ["--mapper", "rbpf", "--odometry-source", "wheel"]),
    ("hector", ["--mapper", "hector"]),
]
KINDS = ["consecutive", "random", "revisit"]


def run(cmd, **kw):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if r.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), r.returncode, r.stderr.strip()[-500:]))
    return r.stdout


def read_poses(path):
    out = []
    with open(path) as f:
        for line in f:
            t = line.split()
            if t and not t[0].startswith("#"):
                out.append((float(t[0]), float(t[1]), float(t[2])))
    return out


def path_length(poses, spacing):
    """Length of the path through the poses at least `spacing` s apart (0: every pose)."""
    length, last = 0.0, None
    for p in poses:
        if last is None or p[0] - last[0] >= spacing:
            if last is not None:
                length += math.hypot(p[1] - last[1], p[2] - last[2])
            last = p
    return length


def score(traj, rel):
    if not os.path.exists(rel) or os.path.getsize(rel) == 0:
        return None
    r = subprocess.run([sys.executable, SCORE, traj, rel, "--json"], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        return None
    return json.loads(r.stdout)


def simulate(cli, out, spec, quick):
    name, world, hz, res, duration, people, returns = spec
    bag = os.path.join(out, name + (".quick" if quick else "") + ".bag")
    if not os.path.exists(bag):
        cmd = [cli, "simulate", "--world", world, "--freq", str(hz), "--res", str(res),
               "--no-telegrams", "--out", bag]
        if quick and duration is not None:
            duration = min(duration, QUICK_DURATION)
        if duration is not None:
            cmd += ["--duration", str(duration)]
        if people:
            cmd += ["--people", str(people)]
        if returns is not None:
            cmd += ["--returns", str(returns)]
        run(cmd)  # the bag is written as BAG.active and renamed when complete
    stem = bag[:-4]
    if not os.path.exists(stem + ".rel") or not os.path.exists(stem + ".truth.txt"):
        run([cli, "truth", "--input", bag, "--trajectory", stem + ".truth.txt",
             "--relations", stem + ".rel"])
    return bag, stem


def map_one(cli, bag, stem, mapper, args):
    traj = "%s.%s.txt" % (stem, mapper)
    t0 = time.time()
    scans_per_s = None
    if args is None:
        run([cli, "truth", "--input", bag, "--odometry", "--trajectory", traj])
    else:
        out = run([cli, "map", "--input", bag, "--trajectory", traj] + args)
        result = [l for l in out.splitlines() if l.startswith("RESULT ")]
        if result:
            fields = dict(kv.split("=", 1) for kv in result[-1].split()[1:] if "=" in kv)
            scans_per_s = float(fields.get("scans_per_s", "nan"))
    row = {"run": os.path.basename(stem), "mapper": mapper, "scans_per_s": scans_per_s,
           "wall_s": time.time() - t0}
    for kind in KINDS + ["all"]:
        rel = stem + (".rel" if kind == "all" else ".%s.rel" % kind)
        s = score(traj, rel)
        row[kind] = None if s is None else s["trans_abs_m"]["mean"]
        row[kind + "_n"] = 0 if s is None else s["matched"]
        if kind == "all" and s is not None:
            row["worst"] = s.get("trans_max_m")
    truth = read_poses(stem + ".truth.txt")
    est = read_poses(traj)
    true_length = path_length(truth, 1.0)
    row["length_m"] = true_length
    row["length_err_1s"] = path_length(est, 1.0) / true_length - 1.0 if true_length > 0 else None
    row["length_err_raw"] = (path_length(est, 0.0) / path_length(truth, 0.0) - 1.0
                             if true_length > 0 else None)
    return row


def fmt_mm(v):
    return "%8s" % ("-" if v is None else "%.1f" % (v * 1000.0))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default="/tmp/lidarmap-accuracy-all")
    ap.add_argument("--quick", action="store_true", help="three 5-minute runs")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--runs", help="comma-separated run names (default: all, or the quick ones)")
    ap.add_argument("--mappers", help="comma-separated mapper names (default: all)")
    ap.add_argument("--markdown", help="also write the table as Markdown to this file")
    a = ap.parse_args()
    cli = os.path.join(a.build, "app", "lidarmap-cli")
    os.makedirs(a.out, exist_ok=True)
    names = a.runs.split(",") if a.runs else (QUICK if a.quick else [r[0] for r in RUNS])
    runs = [r for r in RUNS if r[0] in names]
    if len(runs) != len(names):
        sys.exit("unknown run in --runs; known: " + ", ".join(r[0] for r in RUNS))
    mappers = [m for m in MAPPERS if not a.mappers or m[0] in a.mappers.split(",")]
    t0 = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        sims = {r[0]: pool.submit(simulate, cli, a.out, r, a.quick) for r in runs}
        jobs = []
        for r in runs:
            try:
                bag, stem = sims[r[0]].result()
            except RuntimeError as e:
                print("%s: %s" % (r[0], e), file=sys.stderr)
                continue
            for m, args in mappers:
                jobs.append(pool.submit(map_one, cli, bag, stem, m, args))
        rows = []
        for j in jobs:
            try:
                rows.append(j.result())
            except RuntimeError as e:
                print(e, file=sys.stderr)
    header = ("%-22s %-11s %8s %8s %8s %8s %8s %7s %7s %7s" %
              ("run", "mapper", "consec", "random", "revisit", "all", "worst", "len1s%", "lenraw%",
               "scans/s"))
    print(header + "   (mean translational error, mm)")
    md = ["| run | mapper | consecutive | random | revisit | all | worst | path length (1 s) | scans/s |",
          "|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        le1 = row["length_err_1s"]
        ler = row["length_err_raw"]
        sps = row["scans_per_s"]
        print("%-22s %-11s %s %s %s %s %s %7s %7s %7s" % (
            row["run"], row["mapper"], fmt_mm(row["consecutive"]), fmt_mm(row["random"]),
            fmt_mm(row["revisit"]), fmt_mm(row["all"]), fmt_mm(row.get("worst")),
            "-" if le1 is None else "%+.1f" % (100 * le1), "-" if ler is None else "%+.1f" % (100 * ler),
            "-" if sps is None else "%.0f" % sps))
        md.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            row["run"], row["mapper"], *[fmt_mm(row[k]).strip() for k in KINDS + ["all"]],
            fmt_mm(row.get("worst")).strip(), "-" if le1 is None else "%+.1f %%" % (100 * le1),
            "-" if sps is None else "%.0f" % sps))
    print("%d runs x %d mappers in %.1f min; relations per run: %s" % (
        len(runs), len(mappers), (time.time() - t0) / 60.0,
        ", ".join("%s %d/%d/%d" % (r["run"], r["consecutive_n"], r["random_n"], r["revisit_n"])
                  for r in rows if r["mapper"] == mappers[0][0])))
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write("\n".join(md) + "\n")
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()

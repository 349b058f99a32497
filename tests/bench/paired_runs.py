#!/usr/bin/env python3
"""Two builds' one-thread runs of dem_mill_bench at the same time, one per core, swapping cores.

The two cores of this project's virtual machine do not run at the same speed (the same binary on
both at once: one took 0.70 to 1.17 times as long as the other, and which one was faster changed
within a minute), and the machine's speed drifts by up to 50% within minutes: runs one after the
other compare machine phases as much as builds. Here build A and build B run at the same time,
each pinned to its own core (taskset), and swap cores at every repetition; the geometric mean of
the two ratios B/A of a swapped pair cancels the cores' difference, and both builds see the same
phase. (Both share the memory bandwidth while they run: a figure for one build alone, from a
quiet machine, is the other scripts' job.)

  tests/bench/paired_runs.py BENCH_A BENCH_B SCENE.json [--state CSV] [--steps N] [--pairs P] [--driver]

BENCH_A and BENCH_B are dem_mill_bench executables; --driver times the driver's step loop with
the scene's outputs (dem_mill_bench --driver, each build writing into a temporary directory of
its own). Prints each run's wall time of the steps and the median over the pairs of B/A (below 1:
B is faster).
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile


def start(bench, core, args, driver_dir):
    cmd = ["taskset", "-c", str(core), bench, args.scene, "--threads", "1", "--steps", str(args.steps)]
    if args.state:
        cmd += ["--state", args.state]
    if driver_dir:
        cmd += ["--driver", driver_dir]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def wall_s(proc, bench):
    out, err = proc.communicate()
    if proc.returncode != 0:
        sys.exit(f"{bench} failed ({proc.returncode}):\n{err}")
    return json.loads(out)["wall_s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bench_a")
    ap.add_argument("bench_b")
    ap.add_argument("scene")
    ap.add_argument("--state", help="a final_state.csv to start from (dem_mill_bench --state)")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--pairs", type=int, default=4, help="pairs of runs (each pair swaps the cores once)")
    ap.add_argument("--driver", action="store_true", help="time the driver's loop, outputs and all")
    args = ap.parse_args()
    if args.pairs < 1:
        sys.exit(f"--pairs = {args.pairs}: must be >= 1")

    with tempfile.TemporaryDirectory(prefix="paired_runs_") as out:
        dir_a, dir_b = (os.path.join(out, name) if args.driver else None for name in ("a", "b"))
        run_pairs(args, dir_a, dir_b)


def run_pairs(args, dir_a, dir_b):
    ratios = []
    for rep in range(2 * args.pairs):
        core_a = rep % 2
        a = start(args.bench_a, core_a, args, dir_a)
        b = start(args.bench_b, 1 - core_a, args, dir_b)
        ta, tb = wall_s(a, args.bench_a), wall_s(b, args.bench_b)
        ratios.append(tb / ta)
        print(f"run {rep + 1}: A on core {core_a} {ta:.4f} s, B on core {1 - core_a} {tb:.4f} s, B/A {tb / ta:.3f}",
              flush=True)
    paired = [math.sqrt(ratios[k] * ratios[k + 1]) for k in range(0, len(ratios), 2)]
    print(f"B/A per swapped pair: {', '.join(f'{r:.3f}' for r in paired)}; median {statistics.median(paired):.3f}")


if __name__ == "__main__":
    main()

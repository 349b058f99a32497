#!/usr/bin/env python3
"""Cost per particle-step against the number of balls, libdem beside LIGGGHTS 3.8, on the dense
packing of tests/bench/scenes.h held in a box, in one run, alternating.

    packing_scaling.py BUILD_DIR [--sizes 2000,6000,...] [--cores C] [--warmup W] [--steps N]
                       [--reps R] [--work DIR] [--json OUT.json]

Is the rise of the cost per particle-step with the number of balls (`BM_step_size_ratio`,
docs/performance.md, "Cost against the number of balls") libdem's, or this machine's and the
packing's? Both codes run the same packing with the same law on C cores (--cores, default 1:
LIGGGHTS on C MPI ranks, libdem on C threads), and each code's cost at every size is read against
its own cost at 20,000 balls.

The packing: n balls of 3 mm on the face-centred cubic lattice of `add_dense_packing`, in lattice
order, with its random velocities (+-0.1 m/s per component) and spins (+-100 rad/s), but
compressed less: nearest neighbours 0.999 diameters apart (not 0.995) and every centre moved by up
to 0.02% of a diameter per axis (not 0.5%), so that the scene check accepts its overlaps (drawn
from Python's generator: not the same draws). The benchmarks restart every step from their
packing; a run cannot (free, the overlaps throw it apart within a hundred steps), so here six
plane walls 0.999 radii beyond the outermost centres hold it together. No gravity. The law of
tests/bench/mill_liggghts_law.json (its ball-ball interaction, for the walls too) and of the
LIGGGHTS deck tests/bench/packing.liggghts: Hertz, Mindlin tangential spring with history,
friction 0.2, dashpots from restitution 0.051; velocity Verlet at 2e-6 s, neighbour skin 0.6 mm.
Both codes start from the same values (the scene file and the data file hold the same decimal
digits).

Each repetition runs every (code, size) once, the order rotating by one case from repetition to
repetition: W steps of warm-up (--warmup, default 300: the released overlaps ring down) and N
timed steps (--steps, default 200). Timed: LIGGGHTS' "Loop time" of its second run, and
dem_mill_bench's wall time of the steps after --split-at W. The table gives medians, each code's
cost against its own at 20,000 balls (per particle-step and per pair contact, the contacts counted
at the last step), and libdem's speed against LIGGGHTS'.

Needs: liggghts (apt-get install liggghts; and openmpi-bin for --cores 2), the build's
tests/bench/mill/dem_mill_bench, python3 (stdlib only).
"""
import argparse
import json
import math
import os
import pathlib
import random
import re
import shutil
import statistics
import sys

from liggghts_compare import REPO, finish, libdem_result, loop_runs, machine, on_ranks, start

DIAMETER_M = 3.0e-3
DENSITY = 3600.0
REFERENCE = 20000
# Nearest-neighbour distance and largest offset per axis, in diameters: overlaps of at most 0.16%
# of a diameter (0.1% + 2 x 0.02% x sqrt(2); 4.7 um), which the scene check accepts at the balls'
# speeds (scenes.h's 0.995 and 0.5% give overlaps of up to 54 um, which it refuses as deep: they
# would part at 5 m/s).
NEIGHBOUR_DISTANCE = 0.999
JITTER = 0.0002
DECK = REPO / "tests" / "bench" / "packing.liggghts"
LAW_SCENE = REPO / "tests" / "bench" / "mill_liggghts_law.json"


def dense_packing(n, seed=1):
    """Rows (x, y, z, vx, vy, vz, wx, wy, wz) of add_dense_packing's structure, compressed less."""
    cell = math.sqrt(2.0) * NEIGHBOUR_DISTANCE * DIAMETER_M
    cells = math.ceil((n / 4.0) ** (1.0 / 3.0))
    sites = ((0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5))
    rng = random.Random(seed)

    def jitter(scale):
        return [rng.uniform(-1.0, 1.0) * scale for _ in range(3)]

    rows = []
    for k in range(cells):
        for j in range(cells):
            for i in range(cells):
                for site in sites:
                    if len(rows) == n:
                        return rows
                    offset = jitter(JITTER * DIAMETER_M)
                    centre = [(c + s) * cell + o for c, s, o in zip((i, j, k), site, offset)]
                    rows.append(centre + jitter(0.1) + jitter(100.0))
    return rows


def write_inputs(rows, work, n):
    """The LIGGGHTS data file (ids 1..n) and the libdem scene (ids 0..n-1) of the packing; returns the
    walls' planes: x low, x high, y low, ..."""
    reach = NEIGHBOUR_DISTANCE * DIAMETER_M / 2
    low = [min(r[a] for r in rows) - reach for a in range(3)]
    high = [max(r[a] for r in rows) + reach for a in range(3)]
    data = [f"dense packing of {n} balls (tests/bench/packing_scaling.py)", "", f"{n} atoms", "1 atom types", ""]
    data += [f"{lo - DIAMETER_M!r} {hi + DIAMETER_M!r} {a}lo {a}hi" for lo, hi, a in zip(low, high, "xyz")]
    data += ["", "Atoms", ""]
    data += [f"{k + 1} 1 {DIAMETER_M!r} {DENSITY!r} {r[0]!r} {r[1]!r} {r[2]!r}" for k, r in enumerate(rows)]
    data += ["", "Velocities", ""]
    data += [f"{k + 1} " + " ".join(repr(v) for v in r[3:]) for k, r in enumerate(rows)]
    (work / f"packing_{n}.data").write_text("\n".join(data) + "\n")
    walls = []
    for a, axis in enumerate("xyz"):
        for side, at, sign in (("low", low, 1), ("high", high, -1)):
            point, normal = [0.0, 0.0, 0.0], [0, 0, 0]
            point[a], normal[a] = at[a], sign
            walls.append({"name": f"{axis}_{side}", "type": "plane", "point": point, "normal": normal,
                          "material": "alumina"})
    law = json.loads(LAW_SCENE.read_text())
    scene = {
        "description": f"The dense packing of {n} balls in a box, LIGGGHTS' law (tests/bench/packing_scaling.py).",
        "time": law["time"],
        "gravity": [0, 0, 0],
        "neighbour": law["neighbour"],
        "materials": {"alumina": law["materials"]["alumina"]},
        "interactions": [i for i in law["interactions"] if i["between"] == ["alumina", "alumina"]],
        "particles": [{"id": k, "material": "alumina", "radius": DIAMETER_M / 2, "position": r[0:3], "velocity": r[3:6],
                       "angular_velocity": r[6:9]} for k, r in enumerate(rows)],
        "walls": walls,
        "output": {"final_state": False, "collisions": False, "timeseries_interval": 0.001, "snapshot_interval": 0},
    }
    (work / f"packing_{n}.json").write_text(json.dumps(scene, indent=1) + "\n")
    return [w["point"][a] for a in range(3) for w in walls[2 * a:2 * a + 2]]


def time_liggghts(work, n, cores, warmup, steps, planes):
    wall_vars = []
    for name, at in zip(("xlo", "xhi", "ylo", "yhi", "zlo", "zhi"), planes):
        wall_vars += ["-var", name, repr(at)]
    cmd = ["liggghts", "-in", DECK.name, "-var", "datafile", f"packing_{n}.data", "-var", "warmup", str(warmup),
           "-var", "nsteps", str(steps), "-log", "none"] + wall_vars
    out = finish(start(on_ranks(cmd, cores), work, dict(os.environ, OMP_NUM_THREADS="1")))
    loops = loop_runs(out)
    rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+[0-9.eE+-]+\s+([0-9.eE+-]+)\s*$", out, re.M)
    if len(loops) != 2 or loops[1][1] != steps or not rows or int(rows[-1][0]) != warmup + steps \
            or int(rows[-1][1]) != n:
        sys.exit(f"LIGGGHTS lost balls, or printed no second loop or last thermo row, for {n} balls:\n" + out[-2000:])
    return loops[1][0], float(rows[-1][2])


def time_libdem(build, work, n, cores, warmup, steps):
    cmd = [build / "tests" / "bench" / "mill" / "dem_mill_bench", work / f"packing_{n}.json", "--threads", str(cores),
           "--steps", str(warmup + steps), "--split-at", str(warmup)]
    r = libdem_result(finish(start(cmd, REPO)))
    if r["particles"] != n:
        sys.exit(f"dem_mill_bench ran {r['particles']} balls, not {n}")
    return r["second_wall_s"], float(r["pair_contacts"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", type=pathlib.Path)
    ap.add_argument("--sizes", default="2000,6000,20000,60000,200000,500000")
    ap.add_argument("--cores", type=int, default=1, help="LIGGGHTS' MPI ranks and libdem's threads")
    ap.add_argument("--warmup", type=int, default=300)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--work", type=pathlib.Path, default=pathlib.Path("/tmp/dem_packing_scaling"))
    ap.add_argument("--json", type=pathlib.Path)
    args = ap.parse_args()
    sizes = sorted({int(s) for s in args.sizes.split(",")} | {REFERENCE})
    if min(args.cores, args.warmup, args.steps, args.reps, min(sizes)) < 1:
        sys.exit(f"--cores ({args.cores}), --warmup ({args.warmup}), --steps ({args.steps}), --reps ({args.reps}) "
                 f"and every size ({min(sizes)}) must be at least 1")
    for tool in ("liggghts",) + (("mpirun",) if args.cores > 1 else ()):
        if not shutil.which(tool):
            sys.exit(f"{tool} not found: apt-get install -y liggghts openmpi-bin")
    build = args.build.resolve()
    work = args.work
    work.mkdir(parents=True, exist_ok=True)
    shutil.copy(DECK, work / DECK.name)
    planes = {n: write_inputs(dense_packing(n), work, n) for n in sizes}

    timers = {"liggghts": lambda n: time_liggghts(work, n, args.cores, args.warmup, args.steps, planes[n]),
              "libdem": lambda n: time_libdem(build, work, n, args.cores, args.warmup, args.steps)}
    cases = [(code, n) for n in sizes for code in timers]
    seconds = {c: [] for c in cases}
    contacts = {}
    for rep in range(args.reps):
        shift = rep % len(cases)
        for code, n in cases[shift:] + cases[:shift]:
            wall_s, pair_contacts = timers[code](n)
            seconds[(code, n)].append(wall_s)
            contacts[(code, n)] = pair_contacts
            print(f"rep {rep + 1}: {code} {n} balls {wall_s:.3f} s, {pair_contacts / n:.3f} pair contacts per ball",
                  flush=True)

    cost = {c: statistics.median(s) / (args.steps * c[1]) for c, s in seconds.items()}
    rows = []
    for n in sizes:
        row = {"balls": n}
        for code in timers:
            per_contact = cost[(code, n)] / contacts[(code, n)] * n
            reference_per_contact = cost[(code, REFERENCE)] / contacts[(code, REFERENCE)] * REFERENCE
            row[code] = {"ns_per_particle_step": cost[(code, n)] * 1e9,
                         "pair_contacts_per_ball": contacts[(code, n)] / n,
                         "cost_vs_20000": cost[(code, n)] / cost[(code, REFERENCE)],
                         "cost_per_contact_vs_20000": per_contact / reference_per_contact, "runs_s": seconds[(code, n)]}
        row["libdem_speed_vs_liggghts"] = cost[("liggghts", n)] / cost[("libdem", n)]
        rows.append(row)

    print(f"\n{args.steps} steps per run after {args.warmup}, {args.reps} repetitions, medians, {args.cores} "
          f"core(s); wall time per particle-step; {machine()}")
    print("| balls | LIGGGHTS ns per particle-step | its cost / cost at 20,000 | per pair contact | "
          "libdem ns per particle-step | its cost / cost at 20,000 | per pair contact | libdem speed vs LIGGGHTS | "
          "pair contacts per ball (LIGGGHTS; libdem) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        g, d = r["liggghts"], r["libdem"]
        print(f"| {r['balls']:,} | {g['ns_per_particle_step']:.0f} | {g['cost_vs_20000']:.3f} | "
              f"{g['cost_per_contact_vs_20000']:.3f} | {d['ns_per_particle_step']:.0f} | {d['cost_vs_20000']:.3f} | "
              f"{d['cost_per_contact_vs_20000']:.3f} | {r['libdem_speed_vs_liggghts']:.2f}x | "
              f"{g['pair_contacts_per_ball']:.3f}; {d['pair_contacts_per_ball']:.3f} |")
    for code in timers:
        spread = [r[code]["cost_vs_20000"] for r in rows]
        per_contact = [r[code]["cost_per_contact_vs_20000"] for r in rows]
        print(f"{code}: dearest / cheapest per particle-step {max(spread) / min(spread):.3f}, "
              f"per pair contact {max(per_contact) / min(per_contact):.3f}")
    if args.json:
        report = {"machine": machine(), "cores": args.cores, "warmup": args.warmup, "steps": args.steps,
                  "reps": args.reps, "rows": rows}
        args.json.write_text(json.dumps(report, indent=1) + "\n")


if __name__ == "__main__":
    main()

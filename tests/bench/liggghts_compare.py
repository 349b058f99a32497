#!/usr/bin/env python3
"""libdem beside LIGGGHTS 3.8 on the stirred-mill reference case, in one run, alternating.

    liggghts_compare.py BUILD_DIR [--work DIR] [--steps N] [--reps R] [--state FILE]
                        [--settle-steps S] [--skin M] [--full] [--json OUT.json]

Both codes run the same scene (../shared/bench/liggghts/in.mill.liggghts and
tests/bench/mill_liggghts_law.json: Hertz-Mindlin, restitution 0.051, dt 2e-6 s, skin 0.6 mm) from the
same dense state, with the same neighbour skin (--skin, default the deck's 0.6 mm), for the same N steps, on 1 and on 2 cores; libdem also runs the study's law
(examples/stirred_mill.json). Each repetition runs every case once, in an order that rotates
from one repetition to the next; the table gives medians over the repetitions and the ratios of
medians. Timed: LIGGGHTS' "Loop time" and dem_mill_bench's wall time of its steps (neither
includes reading the input).

The dense state: the media after 0.1 s of the libdem Hertz-Mindlin run from the case's lattice
(--settle-steps, default 50000 steps; or --state FILE, a final_state.csv). At 300 rpm the blades
have then turned half a revolution, which maps the stirrer onto itself, so both codes start the
state with the blades at their t = 0 pose.

--full also runs the whole case from the lattice (100,000 steps, 0.2 s) once per code and core
count and reports the whole-run rate and that of its second half (0.1-0.2 s, the dense phase).

Needs: liggghts and mpirun (apt-get install liggghts openmpi-bin), the build's
tests/bench/mill/dem_mill_bench, python3 (stdlib only).
"""
import argparse
import json
import os
import pathlib
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
DECK_DIR = REPO.parent / "shared" / "bench" / "liggghts"
PARTICLES = 17060


def run(cmd, cwd, env=None):
    out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env)
    if out.returncode != 0:
        sys.exit(f"failed ({out.returncode}): {' '.join(map(str, cmd))}\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}")
    return out.stdout


def write_data_file(lattice_data, state_csv, out_path):
    """The LIGGGHTS data file of the lattice with the media moved to a libdem state
    (LIGGGHTS id = libdem id + 1) and a Velocities section."""
    state = {}
    lines = pathlib.Path(state_csv).read_text().splitlines()
    for line in lines[1:]:
        v = line.split(",")
        state[int(v[0]) + 1] = v[1:]
    src = pathlib.Path(lattice_data).read_text().splitlines()
    atoms = src.index("Atoms")
    out, velocities = src[: atoms + 2], []
    for line in src[atoms + 2:]:
        if not line.strip():
            continue
        f = line.split()
        i = int(f[0])
        if i in state:
            f[4:7] = state[i][0:3]
            velocities.append(f"{i} {' '.join(state[i][3:9])}")
        else:
            velocities.append(f"{i} 0 0 0 0 0 0")
        out.append(" ".join(f))
    out += ["", "Velocities", ""] + velocities
    pathlib.Path(out_path).write_text("\n".join(out) + "\n")


def liggghts_cmd(cores, steps, datafile, skin):
    base = ["liggghts", "-in", "in.mill.liggghts", "-var", "rpm", "300", "-var", "nsteps", str(steps),
            "-var", "stats", "0", "-var", "datafile", datafile, "-var", "skin", repr(skin), "-log", "none"]
    return base if cores == 1 else ["mpirun", "--allow-run-as-root", "-np", str(cores)] + base


def time_liggghts(work, cores, steps, datafile, skin):
    out = run(liggghts_cmd(cores, steps, datafile, skin), work, dict(os.environ, OMP_NUM_THREADS="1"))
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", out)
    if not m:
        sys.exit("no 'Loop time' line in the LIGGGHTS output:\n" + out[-2000:])
    return float(m.group(1)), out


def time_libdem(build, scene, threads, steps, skin, state=None, extra=()):
    cmd = [str(build / "tests" / "bench" / "mill" / "dem_mill_bench"), str(scene), "--threads", str(threads), "--steps", str(steps),
           "--set", f"neighbour.skin={skin!r}"]
    if state:
        cmd += ["--state", str(state)]
    result = json.loads(run(cmd + list(extra), REPO).strip().splitlines()[-1])
    return result["wall_s"], result


def machine():
    cpu = "?"
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    load = os.getloadavg()
    return {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
            "load_average_1_5_15": [round(x, 2) for x in load], "date": time.strftime("%Y-%m-%d %H:%M %Z")}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", type=pathlib.Path)
    ap.add_argument("--work", type=pathlib.Path, default=pathlib.Path("/tmp/dem_liggghts_compare"))
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--state", type=pathlib.Path)
    ap.add_argument("--settle-steps", type=int, default=50000)
    ap.add_argument("--skin", type=float, default=0.0006, help="neighbour skin of both codes, m")
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--json", type=pathlib.Path)
    args = ap.parse_args()
    build = args.build.resolve()
    for tool in ("liggghts", "mpirun"):
        if not shutil.which(tool):
            sys.exit(f"{tool} not found: apt-get install -y liggghts openmpi-bin")
    work = args.work
    work.mkdir(parents=True, exist_ok=True)
    for f in ("in.mill.liggghts", "gen_mill.py"):
        shutil.copy(DECK_DIR / f, work / f)
    run([sys.executable, "gen_mill.py", "mill.data"], work)
    mindlin = REPO / "tests" / "bench" / "mill_liggghts_law.json"
    study = REPO / "examples" / "stirred_mill.json"

    state = args.state
    if state is None:
        state = work / "dense_state.csv"
        if not state.exists():
            print(f"settling: libdem Hertz-Mindlin run of {args.settle_steps} steps from the lattice", flush=True)
            time_libdem(build, mindlin, 2, args.settle_steps, args.skin, extra=["--write-state", str(state)])
    write_data_file(work / "mill.data", state, work / "dense.data")

    cases = [("LIGGGHTS 3.8", "liggghts", 1), ("LIGGGHTS 3.8", "liggghts", 2),
             ("libdem, LIGGGHTS' law", "mindlin", 1), ("libdem, LIGGGHTS' law", "mindlin", 2),
             ("libdem, study's law", "study", 1), ("libdem, study's law", "study", 2)]
    times = {(c[1], c[2]): [] for c in cases}
    details = {}
    for rep in range(args.reps):
        order = cases[rep % len(cases):] + cases[: rep % len(cases)]
        for name, code, cores in order:
            if code == "liggghts":
                t, _ = time_liggghts(work, cores, args.steps, "dense.data", args.skin)
            else:
                t, details[(code, cores)] = time_libdem(build, mindlin if code == "mindlin" else study, cores, args.steps,
                                                        args.skin, state)
            times[(code, cores)].append(t)
            print(f"rep {rep + 1}: {name}, {cores} core(s): {1e3 * t / args.steps:.3f} ms/step", flush=True)

    med = {k: statistics.median(v) for k, v in times.items()}
    rows = []
    print(f"\n{args.steps} steps from the dense state, skin {args.skin} m, {args.reps} repetitions, medians")
    print("| code | cores | ms/step | ns per particle-step per core | particle-steps/s | speed vs LIGGGHTS, same cores | speed-up 1 -> 2 |")
    print("|---|---|---|---|---|---|---|")
    for name, code, cores in cases:
        t = med[(code, cores)] / args.steps
        ratio = med[("liggghts", cores)] / med[(code, cores)]
        speedup = med[(code, 1)] / med[(code, 2)] if cores == 2 else None
        row = {"code": name, "law": code, "cores": cores, "ms_per_step": 1e3 * t,
               "ns_per_particle_step_per_core": 1e9 * t * cores / PARTICLES, "particle_steps_per_s": PARTICLES / t,
               "ratio_vs_liggghts": ratio, "speedup_2_cores": speedup, "samples_s": times[(code, cores)]}
        rows.append(row)
        print(f"| {name} | {cores} | {1e3 * t:.3f} | {row['ns_per_particle_step_per_core']:.1f} | "
              f"{row['particle_steps_per_s']:.3g} | {ratio:.2f}x | {'' if speedup is None else f'{speedup:.2f}x'} |")

    full = []
    if args.full:
        print("\nwhole case from the lattice, 100,000 steps (0.2 s), one run each")
        for name, code, cores in cases:
            if code == "liggghts":
                t, out = time_liggghts(work, cores, 100000, "mill.data", args.skin)
                cpu = [float(m.group(2)) for m in re.finditer(r"^\s*(50000|100000)\s+\S+\s+\S+\s+(\S+)", out, re.M)]
                second = cpu[1] - cpu[0] if len(cpu) == 2 else None
            else:
                t, res = time_libdem(build, mindlin if code == "mindlin" else study, cores, 100000, args.skin,
                                     extra=["--split-at", "50000"])
                second = res.get("second_wall_s")
            entry = {"code": name, "law": code, "cores": cores, "whole_run_s": t, "second_half_s": second}
            full.append(entry)
            print(f"| {name} | {cores} | whole run {t:.1f} s ({1e3 * t / 1e5:.3f} ms/step) | 0.1-0.2 s: "
                  f"{'?' if second is None else f'{1e3 * second / 5e4:.3f} ms/step'} |", flush=True)

    report = {"machine": machine(), "steps": args.steps, "skin_m": args.skin, "reps": args.reps, "state": str(state), "table": rows,
              "full_runs": full, "libdem_run": {f"{k[0]}_{k[1]}": v for k, v in details.items()}}
    print("\nmachine:", json.dumps(report["machine"]))
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""libdem beside LIGGGHTS 3.8 on the stirred-mill reference case, in one run, alternating.

    liggghts_compare.py BUILD_DIR [--work DIR] [--steps N] [--reps R] [--state FILE]
                        [--settle-steps S] [--skin M] [--full [R]] [--paired P] [--balance-by-time]
                        [--in-run R] [--driver] [--json OUT.json]

Both codes run the same scene (../shared/bench/liggghts/in.mill.liggghts and
tests/bench/mill_liggghts_law.json: Hertz-Mindlin, restitution 0.051, dt 2e-6 s, skin 0.6 mm) from the
same dense state, with the same neighbour skin (--skin, default the deck's 0.6 mm), for the same N steps, on 1 and on 2 cores; libdem also runs the study's law
(examples/stirred_mill.json). Each repetition runs every case once, in an order that rotates
from one repetition to the next; the table gives medians over the repetitions and the ratios of
medians. Timed: LIGGGHTS' "Loop time" and dem_mill_bench's wall time of its steps (neither
includes reading the input; for the driver, the time of its step loop, summary.json's
run.loop_wall_time_s, without the setup and the final state and summary written after it).

The dense state: the media after 0.1 s of the libdem Hertz-Mindlin run from the case's lattice
(--settle-steps, default 50000 steps; or --state FILE, a final_state.csv). At 300 rpm the blades
have then turned half a revolution, which maps the stirrer onto itself, so both codes start the
state with the blades at their t = 0 pose.

--paired P also runs P pairs of one-core runs per libdem law with LIGGGHTS and libdem at the same
time, each pinned to its own core (taskset), the cores swapped within a pair: this machine's two
cores differ in speed by up to 30% and its speed drifts by up to 50% within minutes, so runs one
after the other compare machine phases as much as codes; in a pair both codes see the same phase
and the geometric mean of its two ratios cancels the cores' difference. (They share the memory
bandwidth while they run.)

--balance-by-time adds libdem on 2 cores with the force pass split by the threads' measured speed
(dem_mill_bench --balance-by-time; the same trajectory, bitwise), beside the default.

--in-run R also measures libdem's 2-thread speed-up within single runs, R runs per law (and per
split with --balance-by-time): dem_mill_bench --speedup-blocks 100 over 3,000 steps, blocks of 100
steps on 1 and 2 threads in turn, each run's median of the pairs' ratios, beside the machine's own
gain from the second core at the same moments (a compute and a memory kernel) and the time a
cache line takes between the cores. The separate runs of the table compare machine phases as
much as thread counts; LIGGGHTS has no such in-run measurement.

--driver also runs libdem's whole `dem run` loop (dem_mill_bench --driver) with the study's law,
with every output and without the energy ledger and the time-step error estimate
(output.energy_balance = false, output.timestep_error = false), beside LIGGGHTS with its time
series of torque, power, contacts and kinetic energy every 500 steps (the deck's stats = 1); the
driver's rows are compared with that LIGGGHTS run.

--full R also runs the whole case from the lattice (100,000 steps, 0.2 s), R rounds (1 without a
number) of every code and core count in an order that rotates from round to round, and reports the
medians of the whole-run rate, of its ratio to LIGGGHTS and of its second half (0.1-0.2 s, the
dense phase; bare steps only). With --driver the rounds also run LIGGGHTS with its time series and
`dem run`'s loop with every output (the scene's own outputs, VTK snapshots included), as the
README runs it, and without the ledger and the estimate. --reps 0 leaves out the runs from the
dense state (the whole runs' rounds alone).

Needs: liggghts and mpirun (apt-get install liggghts openmpi-bin), the build's
tests/bench/mill/dem_mill_bench, python3 (stdlib only).
"""
import argparse
import json
import math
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


def start(cmd, cwd, env=None, core=None):
    """Starts cmd; with a core, pinned to it (taskset)."""
    pinned = cmd if core is None else ["taskset", "-c", str(core)] + cmd
    return subprocess.Popen([str(c) for c in pinned], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env)


def finish(proc):
    out, err = proc.communicate()
    if proc.returncode != 0:
        sys.exit(f"failed ({proc.returncode}): {' '.join(proc.args)}\n{out[-2000:]}\n{err[-2000:]}")
    return out


def run(cmd, cwd, env=None):
    return finish(start(cmd, cwd, env))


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


def on_ranks(cmd, cores):
    """A LIGGGHTS command line run on `cores` MPI ranks."""
    return cmd if cores == 1 else ["mpirun", "--allow-run-as-root", "-np", str(cores)] + cmd


def loop_runs(out):
    """(seconds, steps, atoms) of every run in a LIGGGHTS output, from its "Loop time" lines."""
    found = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", out)
    return [(float(s), int(n), int(a)) for s, n, a in found]


def liggghts_cmd(cores, steps, datafile, skin, stats=False):
    base = ["liggghts", "-in", "in.mill.liggghts", "-var", "rpm", "300", "-var", "nsteps", str(steps),
            "-var", "stats", "1" if stats else "0", "-var", "datafile", datafile, "-var", "skin", repr(skin),
            "-log", "none"]
    return on_ranks(base, cores)


def start_liggghts(work, cores, steps, datafile, skin, core=None, stats=False):
    return start(liggghts_cmd(cores, steps, datafile, skin, stats), work, dict(os.environ, OMP_NUM_THREADS="1"), core)


def loop_time_s(out):
    runs = loop_runs(out)
    if not runs:
        sys.exit("no 'Loop time' line in the LIGGGHTS output:\n" + out[-2000:])
    return runs[0][0]


def time_liggghts(work, cores, steps, datafile, skin, stats=False):
    out = finish(start_liggghts(work, cores, steps, datafile, skin, stats=stats))
    return loop_time_s(out), out


def start_libdem(build, scene, threads, steps, skin, state=None, extra=(), core=None):
    cmd = [build / "tests" / "bench" / "mill" / "dem_mill_bench", scene, "--threads", str(threads), "--steps", str(steps),
           "--set", f"neighbour.skin={skin!r}"]
    if state:
        cmd += ["--state", state]
    return start(cmd + list(extra), REPO, core=core)


def libdem_result(out):
    return json.loads(out.strip().splitlines()[-1])


def time_libdem(build, scene, threads, steps, skin, state=None, extra=()):
    result = libdem_result(finish(start_libdem(build, scene, threads, steps, skin, state, extra)))
    return result["wall_s"], result


def paired_one_core(build, scenes, work, steps, skin, state, pairs):
    """One-core speed of libdem against LIGGGHTS from runs of both at the same time, one per core,
    the cores swapped within each pair: the cores' different speeds cancel in the geometric mean
    of a pair's two ratios, and both codes see the same machine phase."""
    result = {}
    for code, scene in scenes.items():
        ratios = []
        for rep in range(2 * pairs):
            core = rep % 2
            ligg = start_liggghts(work, 1, steps, "dense.data", skin, core=core)
            dem = start_libdem(build, scene, 1, steps, skin, state, core=1 - core)
            t_ligg, t_dem = loop_time_s(finish(ligg)), libdem_result(finish(dem))["wall_s"]
            ratios.append(t_ligg / t_dem)
            print(f"paired run {rep + 1}, {code}: LIGGGHTS on core {core} {1e3 * t_ligg / steps:.3f} ms/step, "
                  f"libdem on core {1 - core} {1e3 * t_dem / steps:.3f} ms/step", flush=True)
        per_pair = [math.sqrt(ratios[k] * ratios[k + 1]) for k in range(0, len(ratios), 2)]
        result[code] = {"speed_vs_liggghts_per_pair": per_pair, "median": statistics.median(per_pair), "ratios": ratios}
    return result


def in_run_speedups(build, scenes, steps, skin, state, runs):
    """libdem's 2-thread speed-up within single runs (dem_mill_bench --speedup-blocks), `runs`
    runs per case, the cases in turn; the medians over the runs of each run's medians."""
    fields = ("speedup_median", "one_thread_ns_per_particle_step_median", "threads_ns_per_particle_step_median",
              "machine_compute_speedup_median", "machine_memory_speedup_median", "machine_handoff_ns_median")
    samples = {case: [] for case in scenes}
    for rep in range(runs):
        for case, (scene, extra) in scenes.items():
            _, result = time_libdem(build, scene, 2, steps, skin, state, ["--speedup-blocks", "100"] + extra)
            samples[case].append(result)
            print(f"in-run {rep + 1}, {case}: speed-up {result['speedup_median']:.3f}, machine compute "
                  f"{result['machine_compute_speedup_median']:.3f}, memory {result['machine_memory_speedup_median']:.3f}, "
                  f"handoff {result['machine_handoff_ns_median']:.0f} ns", flush=True)
    return {case: {f: statistics.median(r[f] for r in runs_of) for f in fields} | {"runs": runs_of}
            for case, runs_of in samples.items()}


def whole_runs(build, work, cases, scenes, skin, rounds, driver_extra):
    """The whole case from the lattice (100,000 steps, 0.2 s), `rounds` rounds of every case, the
    order rotating from round to round; medians of the whole runs and of their second halves
    (0.1-0.2 s: LIGGGHTS' CPU column of its thermo lines at steps 50,000 and 100,000, libdem's
    --split-at; none for the runs with outputs)."""
    steps = 100000
    samples = {(c[1], c[2]): [] for c in cases}
    print(f"\nwhole case from the lattice, {steps:,} steps (0.2 s), {rounds} round(s)", flush=True)
    for rnd in range(rounds):
        for name, code, cores in cases[rnd % len(cases):] + cases[: rnd % len(cases)]:
            law, _, variant = code.partition("+")
            second = None
            if law == "liggghts":
                t, out = time_liggghts(work, cores, steps, "mill.data", skin, stats=variant == "stats")
                cpu = [float(m.group(2)) for m in re.finditer(r"^\s*(50000|100000)\s+\S+\s+\S+\s+(\S+)", out, re.M)]
                if variant != "stats" and len(cpu) == 2:
                    second = cpu[1] - cpu[0]
            else:
                extra = driver_extra[variant] if variant in driver_extra else ["--split-at", str(steps // 2)] + (
                    ["--balance-by-time"] if variant == "balance" else [])
                t, res = time_libdem(build, scenes[law], cores, steps, skin, extra=extra)
                second = res.get("second_wall_s")
            samples[(code, cores)].append({"whole_run_s": t, "second_half_s": second})
            print(f"whole run, round {rnd + 1}: {name}, {cores} core(s): {t:.1f} s"
                  f"{'' if second is None else f', 0.1-0.2 s {second:.1f} s'}", flush=True)
    med = {k: statistics.median(r["whole_run_s"] for r in v) for k, v in samples.items()}
    print(f"\nwhole runs, medians of {rounds}")
    print("| code | cores | whole run, s | ms/step | speed vs LIGGGHTS, same cores | speed-up 1 -> 2 | 0.1-0.2 s, ms/step |")
    print("|---|---|---|---|---|---|---|")
    rows = []
    for name, code, cores in cases:
        reference = "liggghts+stats" if "driver" in code or "stats" in code else "liggghts"
        halves = [r["second_half_s"] for r in samples[(code, cores)] if r["second_half_s"] is not None]
        second = statistics.median(halves) if halves else None
        one_core = code if "driver" in code or "stats" in code else code.partition("+")[0]
        speedup = med[(one_core, 1)] / med[(code, cores)] if cores == 2 else None
        row = {"code": name, "law": code, "cores": cores, "whole_run_s": med[(code, cores)],
               "ratio_vs_liggghts": med[(reference, cores)] / med[(code, cores)], "speedup_2_cores": speedup,
               "second_half_s": second, "runs": samples[(code, cores)]}
        rows.append(row)
        print(f"| {name} | {cores} | {row['whole_run_s']:.1f} | {1e3 * row['whole_run_s'] / steps:.3f} | "
              f"{row['ratio_vs_liggghts']:.2f}x | {'' if speedup is None else f'{speedup:.2f}x'} | "
              f"{'' if second is None else f'{1e3 * second / (steps // 2):.3f}'} |", flush=True)
    return rows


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
    ap.add_argument("--full", type=int, nargs="?", const=1, default=0, metavar="R",
                    help="also R rounds (default 1) of the whole case from the lattice, 100,000 steps")
    ap.add_argument("--json", type=pathlib.Path)
    ap.add_argument("--balance-by-time", action="store_true",
                    help="also libdem on 2 cores with the force pass split by the threads' measured speed")
    ap.add_argument("--in-run", type=int, default=0, metavar="R",
                    help="also R runs per law of libdem's 2-thread speed-up within one run (blocks of 100 steps)")
    ap.add_argument("--driver", action="store_true",
                    help="also libdem's whole dem run loop, with every output and without the ledger and the "
                         "time-step estimate, beside LIGGGHTS with its time series")
    ap.add_argument("--paired", type=int, default=0, metavar="P",
                    help="also P pairs of one-core runs of LIGGGHTS and libdem at the same time, one per core")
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
    if args.balance_by_time:
        cases += [("libdem, LIGGGHTS' law, split by speed", "mindlin+balance", 2),
                  ("libdem, study's law, split by speed", "study+balance", 2)]
    driver_extra = {"driver": ["--driver", str(work / "driver_out")],
                    "driver_light": ["--driver", str(work / "driver_out"), "--set", "output.energy_balance=false",
                                     "--set", "output.timestep_error=false"]}
    if args.driver:
        cases += [("LIGGGHTS 3.8, with its time series", "liggghts+stats", 1),
                  ("LIGGGHTS 3.8, with its time series", "liggghts+stats", 2),
                  ("libdem's driver, study's law, every output", "study+driver", 1),
                  ("libdem's driver, study's law, every output", "study+driver", 2),
                  ("libdem's driver, study's law, no ledger nor estimate", "study+driver_light", 1),
                  ("libdem's driver, study's law, no ledger nor estimate", "study+driver_light", 2)]
    times = {(c[1], c[2]): [] for c in cases}
    details = {}
    for rep in range(args.reps):
        order = cases[rep % len(cases):] + cases[: rep % len(cases)]
        for name, code, cores in order:
            law, _, variant = code.partition("+")
            if law == "liggghts":
                t, _ = time_liggghts(work, cores, args.steps, "dense.data", args.skin, stats=variant == "stats")
            else:
                extra = ["--balance-by-time"] if variant == "balance" else driver_extra.get(variant, [])
                t, details[(code, cores)] = time_libdem(build, mindlin if law == "mindlin" else study, cores, args.steps,
                                                        args.skin, state, extra)
            times[(code, cores)].append(t)
            print(f"rep {rep + 1}: {name}, {cores} core(s): {1e3 * t / args.steps:.3f} ms/step", flush=True)

    rows = []
    if args.reps > 0:
        med = {k: statistics.median(v) for k, v in times.items()}
        print(f"\n{args.steps} steps from the dense state, skin {args.skin} m, {args.reps} repetitions, medians")
        print("| code | cores | ms/step | ns per particle-step per core | particle-steps/s | speed vs LIGGGHTS, same cores | speed-up 1 -> 2 |")
        print("|---|---|---|---|---|---|---|")
        for name, code, cores in cases:
            t = med[(code, cores)] / args.steps
            # The driver's rows against LIGGGHTS with its own outputs.
            reference = "liggghts+stats" if "driver" in code or code == "liggghts+stats" else "liggghts"
            ratio = med[(reference, cores)] / med[(code, cores)]
            one_core = code if "driver" in code or "stats" in code else code.partition("+")[0]
            speedup = med[(one_core, 1)] / med[(code, 2)] if cores == 2 else None
            row = {"code": name, "law": code, "cores": cores, "ms_per_step": 1e3 * t,
                   "ns_per_particle_step_per_core": 1e9 * t * cores / PARTICLES, "particle_steps_per_s": PARTICLES / t,
                   "ratio_vs_liggghts": ratio, "speedup_2_cores": speedup, "samples_s": times[(code, cores)]}
            rows.append(row)
            print(f"| {name} | {cores} | {1e3 * t:.3f} | {row['ns_per_particle_step_per_core']:.1f} | "
                  f"{row['particle_steps_per_s']:.3g} | {ratio:.2f}x | {'' if speedup is None else f'{speedup:.2f}x'} |")

    paired = {}
    if args.paired > 0:
        print(f"\npaired one-core runs, {args.paired} pairs per law: LIGGGHTS and libdem at the same time, one per core, "
              "cores swapped within a pair")
        paired = paired_one_core(build, {"mindlin": mindlin, "study": study}, work, args.steps, args.skin, state,
                                 args.paired)
        for code, name in (("mindlin", "LIGGGHTS' law"), ("study", "the study's law")):
            per_pair = ", ".join(f"{r:.2f}x" for r in paired[code]["speed_vs_liggghts_per_pair"])
            print(f"libdem, {name}, 1 core: speed vs LIGGGHTS per pair {per_pair}; median {paired[code]['median']:.2f}x")

    in_run = {}
    if args.in_run > 0:
        print(f"\nlibdem's 2-thread speed-up within single runs, {args.in_run} runs per case, 3,000 steps each")
        scenes = {"LIGGGHTS' law": (mindlin, []), "study's law": (study, [])}
        if args.balance_by_time:
            scenes |= {"LIGGGHTS' law, split by speed": (mindlin, ["--balance-by-time"]),
                       "study's law, split by speed": (study, ["--balance-by-time"])}
        in_run = in_run_speedups(build, scenes, 3000, args.skin, state, args.in_run)
        print("| libdem | speed-up (median of runs) | 1 thread, ns per particle-step | 2 threads | machine: compute | "
              "memory | core-to-core handoff, ns |")
        print("|---|---|---|---|---|---|---|")
        for case, r in in_run.items():
            print(f"| {case} | {r['speedup_median']:.2f}x | {r['one_thread_ns_per_particle_step_median']:.1f} | "
                  f"{r['threads_ns_per_particle_step_median']:.1f} | {r['machine_compute_speedup_median']:.2f}x | "
                  f"{r['machine_memory_speedup_median']:.2f}x | {r['machine_handoff_ns_median']:.0f} |")

    full = []
    if args.full > 0:
        full = whole_runs(build, work, cases, {"mindlin": mindlin, "study": study}, args.skin, args.full, driver_extra)

    report = {"machine": machine(), "steps": args.steps, "skin_m": args.skin, "reps": args.reps, "state": str(state), "table": rows,
              "full_runs": full, "paired_one_core": paired, "in_run_speedup": in_run, "libdem_run": {f"{k[0]}_{k[1]}": v for k, v in details.items()}}
    print("\nmachine:", json.dumps(report["machine"]))
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Cost per particle-step of libdem against the number of balls, on the reference mill scaled up
or down: the pot, the blades and the blade heights scaled by s = (N_media / 16,736)^(1/3) (same
fill fraction), the speed set for the same blade tip speed (1.27 m/s, 300 rpm at the reference
size).

    mill_scaling.py BUILD_DIR [--sizes 2000,17060,...] [--threads 1,2] [--states DIR]
                    [--settle-ms T] [--settle-stages K] [--warmup W] [--steps S] [--reps R]
                    [--against OTHER_BUILD_DIR] [--work DIR] [--json OUT.json] [--png OUT.png]

The media start on a simple cubic lattice of pitch 3.01 mm (a 10 um gap).

With --states DIR (the fair curve) every size is first settled once into DIR/mill_N.state.csv
(skipped when that file exists; the file is the final_state.csv of dem_mill_bench
--write-state). The rule, the same for every size: run the scaled mill from the lattice for
T = T_ref x sqrt(s) of simulated time (--settle-ms T_ref, default 35 ms; s as above): the time
scale of a fall through a bed whose depth grows as s (the lattice lands from the bottom up, the
gaps to close grow with the depth). The stirrer then turns 1,800 deg/s x T_ref / sqrt(s) (63 deg
at the reference size for 35 ms, 36 deg at 500,000 balls). The settling runs on ONE thread
under `nice -n 10` (--settle-nice), in K stages of T/K (--settle-stages, default 4), each stage
starting from the last one's state with the blades turned to where the last stage left them;
pair and wall contacts per ball at the end of every stage go to DIR/mill_N.settle.json, so one
can see whether they have stopped rising (a stage restart drops the contact histories: the
incremental normal forces and tangential springs start again from zero).

Then every size is timed from its state (--state, the blades turned by the settling angle) on
each of --threads: W steps of warm-up after loading the state (default 300, the restart's
transient) and S timed steps (default 500, dem_mill_bench --split-at W); --reps R repetitions
(default 3), each running every (size, threads) case once, in an order that rotates by one case
from one repetition to the next; the rows give medians. Rows report pair contacts per ball at the
last timed step, so the reader can see the states are comparable.

Without --states: the old, unfair curve: W steps (default 1500, 3 ms) from the lattice, then S.

With --against OTHER_BUILD_DIR each run is paired with the same run of the other build, right
after or right before it (the order swaps from one repetition to the next), and each row adds the
median of the pairs' ratios of the cost, this build / the other, side by side in one run.

Prints ns per particle-step (per core: wall time x threads / (N steps)), the library's heap bytes
per ball and the peak resident set per ball. Needs python3; --png also matplotlib.
"""
import argparse
import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
REFERENCE_MEDIA = 16736
BALL_D = 3.0e-3


def scaled_scene(n_media, pitch=3.01e-3):
    scene = json.loads((REPO / "examples" / "stirred_mill.json").read_text())
    s = (n_media / REFERENCE_MEDIA) ** (1.0 / 3.0)
    pot_r, pot_h = 0.051 * s, 0.135 * s
    along = max(3, 2 * round(27 * s / 2.0 + 0.5) - 1)  # odd: a ball on the axis
    tip = (along - 1) / 2 * BALL_D + BALL_D / 2
    scene["stirrer"]["rpm"] = 300.0 * 0.0405 / tip
    for blade in scene["stirrer"]["blades"]:
        blade["centre_height"] *= s
        blade["balls_along"] = along
    gen = scene["generators"][0]
    gen["pitch"] = pitch
    gen["origin"] = [0, 0, BALL_D / 2 + 0.15e-3]
    gen["region"]["radius"] = pot_r - BALL_D / 2 - 0.15e-3
    gen["region"]["z_max"] = pot_h - BALL_D / 2
    gen["clearance_from_stirrer"] = BALL_D + 0.05e-3
    gen["count"] = n_media
    for wall in scene["walls"]:
        if wall["type"] == "cylinder":
            wall["radius"] = pot_r
        if wall["name"] == "lid":
            wall["point"] = [0, 0, pot_h]
    scene["output"] = {"final_state": False, "collisions": False, "snapshot_interval": 0}
    return scene, 4 * 3 * along


def scene_for_total(total):
    """The scaled scene with `total` balls in all (the blades take 12 x balls_along of them)."""
    media = total
    for _ in range(5):
        scene, blade_balls = scaled_scene(media)
        media = total - blade_balls
    media = scene["generators"][0]["count"]  # the count the scene was built with
    return scene, media, (media / REFERENCE_MEDIA) ** (1.0 / 3.0)


def turned(scene, seconds):
    """The scene with every blade turned to where the stirrer is after `seconds` (ramp time 0)."""
    out = json.loads(json.dumps(scene))
    angle = out["stirrer"]["rpm"] * 360.0 / 60.0 * seconds
    for blade in out["stirrer"]["blades"]:
        blade["angle_deg"] = math.fmod(blade.get("angle_deg", 0.0) + angle, 360.0)
    return out


def run_tool(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def settle(tool, total, states, work, args):
    """Writes states/mill_N.state.csv and mill_N.settle.json unless the state exists."""
    state = states / f"mill_{total}.state.csv"
    if state.exists():
        print(f"settle {total}: {state} exists, kept", flush=True)
        return
    scene, media, s = scene_for_total(total)
    dt = scene["time"]["dt"]
    settle_s = args.settle_ms * 1e-3 * math.sqrt(s)
    total_steps = round(settle_s / dt)
    bounds = [round(total_steps * (k + 1) / args.settle_stages) for k in range(args.settle_stages)]
    stages, done, previous = [], 0, None
    for k, end in enumerate(bounds):
        path = work / f"mill_{total}.settle{k + 1}.json"
        path.write_text(json.dumps(turned(scene, done * dt), indent=1))
        out_state = states / f"mill_{total}.stage{k + 1}.csv.tmp"
        cmd = ["nice", "-n", str(args.settle_nice), str(tool), str(path), "--threads", "1", "--steps",
               str(end - done), "--write-state", str(out_state)]
        if previous:
            cmd += ["--state", str(previous)]
        started = time.time()
        r = run_tool(cmd)
        stage = {"stage": k + 1, "end_time_s": end * dt, "steps": end - done, "wall_s": r["wall_s"],
                 "process_s": time.time() - started, "pair_contacts_per_ball": r["pair_contacts"] / r["particles"],
                 "wall_contacts_per_ball": r["wall_contacts"] / r["particles"],
                 "pair_candidates_per_ball": r["pair_candidates"] / r["particles"],
                 "ns_per_particle_step": r["ns_per_particle_step"]}
        stages.append(stage)
        print(f"settle {total}: " + json.dumps(stage), flush=True)
        if previous:
            previous.unlink()
        previous, done = out_state, end
    rows = sum(1 for _ in previous.open()) - 1
    media = scene["generators"][0]["count"]
    if rows != media:
        sys.exit(f"{previous}: {rows} media rows, the scene has {media}")
    info = {"balls": total, "media": media, "scale": s, "rpm": scene["stirrer"]["rpm"],
            "rule": f"T = {args.settle_ms} ms x sqrt(s) from the lattice, 1 thread, {args.settle_stages} stages",
            "settle_ms_reference": args.settle_ms, "settle_time_s": done * dt, "settle_steps": done,
            "stirrer_turned_deg": scene["stirrer"]["rpm"] * 6.0 * done * dt, "stages": stages,
            "tool": str(tool), "written": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())}
    (states / f"mill_{total}.settle.json").write_text(json.dumps(info, indent=1) + "\n")
    os.replace(previous, state)


def plot(results, png, fair):
    """The PNG: cost per particle-step per core and pair contacts per ball against the balls."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    for threads in sorted({r["threads"] for r in results}):
        rows = [r for r in results if r["threads"] == threads]
        ax.plot([r["particles"] for r in rows], [r["ns_per_particle_step_per_core"] for r in rows], "o-",
                label=f"{threads} thread{'s' if threads > 1 else ''}")
    rows = [r for r in results if r["threads"] == min(r["threads"] for r in results)]
    bx.plot([r["particles"] for r in rows], [r["pair_contacts_per_ball"] for r in rows], "s-", color="gray")
    ax.set_xscale("log")
    ax.set_ylim(bottom=0)
    bx.set_ylim(bottom=0)
    bx.set_xlabel("balls")
    ax.set_ylabel("ns per particle-step per core")
    bx.set_ylabel("pair contacts per ball\n(timed steps)")
    what = "each size from its settled state" if fair else "3 ms after the lattice"
    ax.set_title(f"libdem, reference mill scaled (same fill fraction, tip speed),\n{what}", fontsize=10)
    for a in (ax, bx):
        a.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", type=pathlib.Path)
    ap.add_argument("--sizes", default="2000,6000,17060,50000,150000,500000")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--states", type=pathlib.Path, help="settle each size into DIR/mill_N.state.csv, time from it")
    ap.add_argument("--settle-ms", type=float, default=35.0, help="T_ref: settle for T_ref x sqrt(s) of simulated time")
    ap.add_argument("--settle-stages", type=int, default=4)
    ap.add_argument("--settle-nice", type=int, default=10)
    ap.add_argument("--settle-only", action="store_true", help="write the missing states, time nothing")
    ap.add_argument("--warmup", type=int, help="steps before the timed ones (300 from a state, 1500 without)")
    ap.add_argument("--steps", type=int, help="timed steps (default 500 from a state, 1000 without)")
    ap.add_argument("--reps", type=int, help="repetitions (default 3 from a state, 1 without)")
    ap.add_argument("--against", type=pathlib.Path, help="another build dir, timed beside this one run by run")
    ap.add_argument("--work", type=pathlib.Path, default=pathlib.Path("/tmp/dem_mill_scaling"))
    ap.add_argument("--json", type=pathlib.Path)
    ap.add_argument("--png", type=pathlib.Path)
    args = ap.parse_args()
    if args.png:
        try:  # before the runs, which take minutes to hours: not after them
            import matplotlib  # noqa: F401
        except ImportError:
            sys.exit(f"--png {args.png}: {sys.executable} has no matplotlib; run with a python3 that has it "
                     "(e.g. /usr/bin/python3 with Debian's python3-matplotlib), or leave out --png")
    fair = args.states is not None
    warmup = args.warmup if args.warmup is not None else (300 if fair else 1500)
    steps = args.steps if args.steps is not None else (500 if fair else 1000)
    reps = args.reps if args.reps is not None else (3 if fair else 1)
    tool = args.build.resolve() / "tests" / "bench" / "mill" / "dem_mill_bench"
    other_tool = args.against.resolve() / "tests" / "bench" / "mill" / "dem_mill_bench" if args.against else None
    for t in (tool, other_tool):
        if t and not t.is_file():
            sys.exit(f"{t}: not found; build the dem_mill_bench target in that build directory first")
    args.work.mkdir(parents=True, exist_ok=True)
    sizes = [int(x) for x in args.sizes.split(",")]
    thread_counts = [int(x) for x in args.threads.split(",")]

    cases, info = [], {}
    for total in sizes:
        scene, media, s = scene_for_total(total)
        state = None
        if fair:
            args.states.mkdir(parents=True, exist_ok=True)
            settle(tool, total, args.states, args.work, args)
            info[total] = json.loads((args.states / f"mill_{total}.settle.json").read_text())
            scene = turned(scene, info[total]["settle_time_s"])
            state = args.states / f"mill_{total}.state.csv"
        path = args.work / f"mill_{total}.json"
        path.write_text(json.dumps(scene, indent=1))
        for threads in thread_counts:
            cases.append((total, threads, path, state, scene["stirrer"]["rpm"]))
    if args.settle_only:
        return

    samples = {(c[0], c[1]): [] for c in cases}
    other_samples = {(c[0], c[1]): [] for c in cases}
    for rep in range(reps):
        order = cases[rep % len(cases):] + cases[:rep % len(cases)]
        for total, threads, path, state, _ in order:
            args_of_run = [str(path), "--threads", str(threads), "--steps", str(warmup + steps), "--split-at", str(warmup)]
            if state:
                args_of_run += ["--state", str(state)]
            pair = [(tool, samples)] + ([(other_tool, other_samples)] if other_tool else [])
            for run_tool_path, into in (pair if rep % 2 == 0 else pair[::-1]):
                r = run_tool([str(run_tool_path)] + args_of_run)
                into[(total, threads)].append(r)
                which = " (other build)" if into is other_samples else ""
                print(f"rep {rep + 1} {total} balls {threads} thread(s){which}: "
                      f"{r['second_ns_per_particle_step'] * threads:.1f} ns per particle-step per core, "
                      f"{r['pair_contacts'] / r['particles']:.3f} pair contacts per ball", flush=True)

    results = []
    for total, threads, path, state, rpm in cases:
        runs = samples[(total, threads)]
        ns = [x["second_ns_per_particle_step"] * threads for x in runs]
        r = runs[0]
        row = {"particles": r["particles"], "threads": threads, "ns_per_particle_step_per_core": statistics.median(ns),
               "pair_contacts_per_ball": statistics.median(x["pair_contacts"] / x["particles"] for x in runs),
               "library_bytes_per_ball": statistics.median(x["library_bytes_per_ball"] for x in runs),
               "peak_rss_bytes_per_ball": statistics.median(x["peak_rss_bytes_per_ball"] for x in runs), "rpm": rpm,
               "wall_contacts_per_ball": statistics.median(x["wall_contacts"] / x["particles"] for x in runs),
               "pair_candidates_per_ball": statistics.median(x["pair_candidates"] / x["particles"] for x in runs),
               "samples_ns_per_particle_step_per_core": ns, "warmup_steps": warmup, "timed_steps": steps}
        if other_tool:
            other = [x["second_ns_per_particle_step"] * threads for x in other_samples[(total, threads)]]
            row["against"] = str(args.against)
            row["against_ns_per_particle_step_per_core"] = statistics.median(other)
            row["samples_ratio_to_against"] = [a / b for a, b in zip(ns, other)]
            row["ratio_to_against"] = statistics.median(row["samples_ratio_to_against"])
        if fair:
            row["state"] = str(state)
            row["settle_time_s"] = info[total]["settle_time_s"]
            row["settle_pair_contacts_per_ball"] = [st["pair_contacts_per_ball"] for st in info[total]["stages"]]
        results.append(row)
        print(json.dumps(row), flush=True)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    if args.png:
        plot(results, args.png, fair)


if __name__ == "__main__":
    main()

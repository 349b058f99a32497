#!/usr/bin/env python3
"""Cost per particle-step of libdem against the number of balls, on the reference mill scaled up
or down: the pot, the blades and the blade heights scaled by s = (N_media / 16,736)^(1/3) (same
fill fraction), the speed set for the same blade tip speed (1.27 m/s, 300 rpm at the reference
size).

    mill_scaling.py BUILD_DIR [--sizes 2000,17060,...] [--threads 1,2] [--states DIR]
                    [--settle-ms T] [--settle-stages K] [--warmup W] [--steps S] [--reps R]
                    [--against OTHER_BUILD_DIR | --liggghts] [--work DIR] [--json OUT.json]
                    [--png OUT.png]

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

With --liggghts (needs --states) each run is paired the same way with LIGGGHTS 3.8 on the same
case: the shared deck ../shared/bench/liggghts/in.mill.liggghts with its pot's radius and lid
height scaled (the only lines changed, and a warm-up run of W steps before its timed run), on T
MPI ranks for T threads, from the same state (a data file of every ball, the blades turned as in
libdem's scene, written by dem_mill_bench --steps 0 --write-all-state). libdem then runs the law
of that deck (tests/bench/mill_liggghts_law.json's interactions and integrator) instead of the
study's. Timed: LIGGGHTS' "Loop time" of its second run; its pair contacts are counted at the last
step (compute contact/atom). Each row adds LIGGGHTS' cost and the median of the pairs' ratios of
LIGGGHTS' time to libdem's; the end prints, for each code and thread count, the dearest size's
cost over the cheapest's, per particle-step and per pair contact (the issue's "flat within 20%").
Needs liggghts and, for 2 threads, mpirun (apt-get install liggghts openmpi-bin).

Prints ns per particle-step (per core: wall time x threads / (N steps)), the library's heap bytes
per ball and the peak resident set per ball. Needs python3; --png also matplotlib.
"""
import argparse
import json
import math
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import time

from liggghts_compare import DECK_DIR, finish, loop_runs, machine, on_ranks, start

REPO = pathlib.Path(__file__).resolve().parents[2]
REFERENCE_MEDIA = 16736
BALL_D = 3.0e-3
BALL_DENSITY = 3600.0  # kg/m^3, the media's and the blades' (examples/stirred_mill.json)
STUDY_LAW = REPO / "examples" / "stirred_mill.json"
LIGGGHTS_LAW = REPO / "tests" / "bench" / "mill_liggghts_law.json"
LIGGGHTS_DECK = DECK_DIR / "in.mill.liggghts"


def scaled_scene(n_media, pitch=3.01e-3, base=STUDY_LAW):
    scene = json.loads(base.read_text())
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


def scene_for_total(total, base=STUDY_LAW):
    """The scaled scene with `total` balls in all (the blades take 12 x balls_along of them)."""
    media = total
    for _ in range(5):
        scene, blade_balls = scaled_scene(media, base=base)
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


def pot_of(scene):
    """The pot's radius and lid height (m) of a scaled scene."""
    radius = [w["radius"] for w in scene["walls"] if w["type"] == "cylinder"]
    lid = [w["point"][2] for w in scene["walls"] if w["name"] == "lid"]
    if len(radius) != 1 or len(lid) != 1:
        sys.exit("the scaled scene has not one cylinder wall and one wall named 'lid'")
    return radius[0], lid[0]


def write_liggghts_inputs(tool, total, scene, scene_path, state, work, warmup):
    """The LIGGGHTS deck and data file of one size: the shared deck with the pot scaled and a
    warm-up run before the timed one; every ball of libdem's scene as loaded from the state (LIGGGHTS
    id = libdem id + 1; type 1 media, the ids in the state file; type 2 blade balls)."""
    gen = scene["generators"][0]
    material = scene["materials"][gen["material"]]
    if gen["radius"] != BALL_D / 2 or material["density"] != BALL_DENSITY:
        sys.exit(f"{scene_path}: the data file assumes balls of {BALL_D} m and {BALL_DENSITY} kg/m^3")
    pot_r, pot_h = pot_of(scene)
    deck = LIGGGHTS_DECK.read_text()
    for old, new in (("zcylinder 0.051 ", f"zcylinder {pot_r!r} "), ("zplane 0.135 ", f"zplane {pot_h!r} "),
                     ("run ${nsteps}", f"run {warmup}\nrun ${{nsteps}}")):
        if deck.count(old) != 1:
            sys.exit(f"{LIGGGHTS_DECK}: expected '{old}' once (the pot's size, the run); the deck has changed")
        deck = deck.replace(old, new)
    (work / f"in.mill_{total}.liggghts").write_text(deck)
    everything = work / f"mill_{total}.all.csv"
    run_tool([str(tool), str(scene_path), "--steps", "0", "--state", str(state), "--write-all-state", str(everything)])
    media = {line.split(",", 1)[0] for line in state.read_text().splitlines()[1:]}
    rows = [line.split(",") for line in everything.read_text().splitlines()[1:]]
    half = pot_r + BALL_D
    data = [f"scaled stirred mill, {total} balls (tests/bench/mill_scaling.py)", "", f"{len(rows)} atoms",
            "3 atom types", "", f"{-half!r} {half!r} xlo xhi", f"{-half!r} {half!r} ylo yhi",
            f"{-BALL_D!r} {2 * pot_h!r} zlo zhi", "", "Atoms", ""]
    data += [f"{int(r[0]) + 1} {1 if r[0] in media else 2} {BALL_D!r} {BALL_DENSITY!r} {' '.join(r[1:4])}" for r in rows]
    data += ["", "Velocities", ""] + [f"{int(r[0]) + 1} {' '.join(r[4:10])}" for r in rows]
    (work / f"mill_{total}.data").write_text("\n".join(data) + "\n")
    everything.unlink()


def time_liggghts(work, total, threads, rpm, warmup, steps):
    """dem_mill_bench's fields that the rows read, from LIGGGHTS' second run on `threads` ranks."""
    cmd = ["liggghts", "-in", f"in.mill_{total}.liggghts", "-var", "rpm", repr(rpm), "-var", "nsteps", str(steps),
           "-var", "stats", "1", "-var", "every", str(warmup + steps), "-var", "datafile", f"mill_{total}.data",
           "-log", "none"]
    out = finish(start(on_ranks(cmd, threads), work, dict(os.environ, OMP_NUM_THREADS="1")))
    loops = loop_runs(out)
    # thermo: step time atoms cpu T P pair_contacts ke
    last = [f for f in (line.split() for line in out.splitlines()) if len(f) == 8 and f[0] == str(warmup + steps)]
    if len(loops) != 2 or loops[1][1] != steps or not last:
        sys.exit(f"LIGGGHTS printed no second loop of {steps} steps or no last thermo row, {total} balls:\n" + out[-2000:])
    atoms = loops[1][2]
    if atoms != int(last[-1][2]):
        sys.exit(f"LIGGGHTS lost balls: {last[-1][2]} of {atoms}, {total} balls")
    return {"particles": atoms, "second_ns_per_particle_step": 1e9 * loops[1][0] / (atoms * steps),
            "pair_contacts": float(last[-1][6])}


def print_beside_liggghts(results, warmup, steps, reps):
    """The table of --liggghts, and each code's spread over the sizes."""
    print(f"\n{steps} steps per run after {warmup}, {reps} repetitions, medians; wall time per particle-step per "
          f"core; {machine()}")
    print("| balls | threads | pair contacts per ball (LIGGGHTS; libdem) | LIGGGHTS, ns | libdem, ns | "
          "libdem speed vs LIGGGHTS (pairs' median) |")
    print("|---|---|---|---|---|---|")
    for r in results:
        print(f"| {r['particles']:,} | {r['threads']} | {r['liggghts_pair_contacts_per_ball']:.3f}; "
              f"{r['pair_contacts_per_ball']:.3f} | {r['liggghts_ns_per_particle_step_per_core']:.1f} | "
              f"{r['ns_per_particle_step_per_core']:.1f} | {r['libdem_speed_vs_liggghts']:.2f}x |")
    for threads in sorted({r["threads"] for r in results}):
        rows = [r for r in results if r["threads"] == threads]
        for code, ns_key, contacts_key in (("LIGGGHTS", "liggghts_ns_per_particle_step_per_core",
                                            "liggghts_pair_contacts_per_ball"),
                                           ("libdem", "ns_per_particle_step_per_core", "pair_contacts_per_ball")):
            cost = [r[ns_key] for r in rows]
            per_contact = [r[ns_key] / r[contacts_key] for r in rows]
            print(f"{threads} thread(s), {code}: dearest / cheapest per particle-step {max(cost) / min(cost):.2f}, "
                  f"per pair contact {max(per_contact) / min(per_contact):.2f}")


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
    ap.add_argument("--liggghts", action="store_true",
                    help="LIGGGHTS 3.8 timed beside libdem run by run, both with the deck's law (needs --states)")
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
    if args.liggghts and (not fair or args.against):
        sys.exit("--liggghts needs --states DIR (both codes start from the same settled state) and no --against")
    if args.liggghts:
        for needed in ("liggghts",) + (("mpirun",) if any(int(x) > 1 for x in args.threads.split(",")) else ()):
            if not shutil.which(needed):
                sys.exit(f"{needed} not found: apt-get install -y liggghts openmpi-bin")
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
        if args.liggghts:  # the same size, blades and speed, with the deck's law
            law_scene, law_media, _ = scene_for_total(total, LIGGGHTS_LAW)
            if law_media != media:
                sys.exit(f"{LIGGGHTS_LAW}: scaled to {total} balls it holds {law_media} media, not {media}")
            scene = turned(law_scene, info[total]["settle_time_s"])
        path = args.work / f"mill_{total}.json"
        path.write_text(json.dumps(scene, indent=1))
        if args.liggghts and not args.settle_only:
            write_liggghts_inputs(tool, total, scene, path, state, args.work, warmup)
        for threads in thread_counts:
            cases.append((total, threads, path, state, scene["stirrer"]["rpm"]))
    if args.settle_only:
        return

    samples = {(c[0], c[1]): [] for c in cases}
    other_samples = {(c[0], c[1]): [] for c in cases}
    for rep in range(reps):
        order = cases[rep % len(cases):] + cases[:rep % len(cases)]
        for total, threads, path, state, rpm in order:
            args_of_run = [str(path), "--threads", str(threads), "--steps", str(warmup + steps), "--split-at", str(warmup)]
            if state:
                args_of_run += ["--state", str(state)]
            pair = [(lambda: run_tool([str(tool)] + args_of_run), samples)]
            if other_tool:
                pair.append((lambda: run_tool([str(other_tool)] + args_of_run), other_samples))
            if args.liggghts:
                pair.append((lambda: time_liggghts(args.work, total, threads, rpm, warmup, steps), other_samples))
            for timed_run, into in (pair if rep % 2 == 0 else pair[::-1]):
                r = timed_run()
                into[(total, threads)].append(r)
                which = "" if into is samples else (" (LIGGGHTS)" if args.liggghts else " (other build)")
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
        if args.liggghts:
            runs_g = other_samples[(total, threads)]
            other = [x["second_ns_per_particle_step"] * threads for x in runs_g]
            row["liggghts_ns_per_particle_step_per_core"] = statistics.median(other)
            row["liggghts_pair_contacts_per_ball"] = statistics.median(x["pair_contacts"] / x["particles"] for x in runs_g)
            row["liggghts_samples_ns_per_particle_step_per_core"] = other
            row["libdem_speed_vs_liggghts"] = statistics.median(b / a for a, b in zip(ns, other))
        if fair:
            row["state"] = str(state)
            row["settle_time_s"] = info[total]["settle_time_s"]
            row["settle_pair_contacts_per_ball"] = [st["pair_contacts_per_ball"] for st in info[total]["stages"]]
        results.append(row)
        print(json.dumps(row), flush=True)
    if args.liggghts:
        print_beside_liggghts(results, warmup, steps, reps)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    if args.png:
        plot(results, args.png, fair)


if __name__ == "__main__":
    main()

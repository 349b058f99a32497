#!/usr/bin/env python3
"""Cost per particle-step of libdem against the number of balls, on the reference mill scaled up
or down: the pot, the blades and the blade heights scaled by s = (N / 16,736)^(1/3) (same fill
fraction), the speed set for the same blade tip speed (1.27 m/s, 300 rpm at the reference size).

    mill_scaling.py BUILD_DIR [--sizes 2000,17060,...] [--threads 1,2] [--warmup W] [--steps S]
                    [--reps R] [--json OUT.json] [--png OUT.png]

The media start on a simple cubic lattice of pitch 3.01 mm (a 10 um gap) so that the bed is
dense after a short fall: W steps of warm-up (default 1500, 3 ms), then S timed steps (default
1000) with dem_mill_bench --split-at W. Prints ns per particle-step (per core: wall time x
threads / (N steps)), the library's heap bytes per ball and the peak resident set per ball.
Needs python3; --png also numpy-free matplotlib.
"""
import argparse
import json
import math
import pathlib
import statistics
import subprocess
import sys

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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", type=pathlib.Path)
    ap.add_argument("--sizes", default="2000,6000,17060,50000,150000,500000")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--warmup", type=int, default=1500)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--reps", type=int, default=1)
    ap.add_argument("--work", type=pathlib.Path, default=pathlib.Path("/tmp/dem_mill_scaling"))
    ap.add_argument("--json", type=pathlib.Path)
    ap.add_argument("--png", type=pathlib.Path)
    args = ap.parse_args()
    tool = args.build.resolve() / "tests" / "bench" / "mill" / "dem_mill_bench"
    args.work.mkdir(parents=True, exist_ok=True)
    results = []
    for total in [int(x) for x in args.sizes.split(",")]:
        # Total balls requested; the blades take 12 x balls_along of them.
        media = total
        for _ in range(5):
            scene, blade_balls = scaled_scene(media)
            media = total - blade_balls
        path = args.work / f"mill_{total}.json"
        path.write_text(json.dumps(scene, indent=1))
        for threads in [int(x) for x in args.threads.split(",")]:
            samples = []
            for _ in range(args.reps):
                cmd = [str(tool), str(path), "--threads", str(threads), "--steps", str(args.warmup + args.steps),
                       "--split-at", str(args.warmup)]
                out = subprocess.run(cmd, capture_output=True, text=True)
                if out.returncode != 0:
                    sys.exit(f"failed: {' '.join(cmd)}\n{out.stderr}")
                samples.append(json.loads(out.stdout.strip().splitlines()[-1]))
            ns = statistics.median(r["second_ns_per_particle_step"] for r in samples) * threads
            r = samples[0]
            row = {"particles": r["particles"], "threads": threads, "ns_per_particle_step_per_core": ns,
                   "pair_contacts_per_ball": r["pair_contacts"] / r["particles"],
                   "library_bytes_per_ball": r["library_bytes_per_ball"],
                   "peak_rss_bytes_per_ball": r["peak_rss_bytes_per_ball"], "rpm": scene["stirrer"]["rpm"]}
            results.append(row)
            print(json.dumps(row), flush=True)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    if args.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        for threads in sorted({r["threads"] for r in results}):
            rows = [r for r in results if r["threads"] == threads]
            ax.plot([r["particles"] for r in rows], [r["ns_per_particle_step_per_core"] for r in rows], "o-",
                    label=f"{threads} thread{'s' if threads > 1 else ''}")
        ax.set_xscale("log")
        ax.set_ylim(bottom=0)
        ax.set_xlabel("balls")
        ax.set_ylabel("ns per particle-step per core")
        ax.set_title("libdem, reference mill scaled (same fill fraction and tip speed)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.png, dpi=120)


if __name__ == "__main__":
    main()

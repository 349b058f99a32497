#!/usr/bin/env python3
"""The stability map of docs/stability.md: the largest stable time step of a two-ball head-on
impact against stiffness and impact speed, for every integrator and contact law, measured by
`dem check` (the same bisection `dem run` refuses by) next to the closed-form estimates.

    stability_map.py DEM_BINARY OUT_DIR [--jobs N]
    stability_map.py --print-scene LAW,INTEGRATOR,E,V     (one point's scene, for dem check)

For each law, integrator, Young's modulus E (1e7 to 3.8e11 Pa) and impact speed v (0.1 to 50 m/s)
it writes a scene of two alumina-density balls of 1.5 mm radius meeting head-on at v, runs
`DEM_BINARY check --json` on it and keeps the measured limit and the estimates of its one case.
The linear law gets the Hertz tangent stiffness of the same impact at its deepest overlap,
k = 2 E* sqrt(R* delta_max), so that both laws are compared at the same stiffness. Writes
  OUT_DIR/stability_map.csv  one row per run
  OUT_DIR/stability_map.png  top: the limit against E at 0.1, 2 and 50 m/s with the Hertz contact
                             time and the Rayleigh time; bottom: omega_max dt_limit against v for
                             every E, with the damped oscillator's bound
and prints the key numbers quoted in docs/stability.md. Needs numpy and matplotlib
(Debian's /usr/bin/python3 has both).
"""
import argparse
import concurrent.futures
import csv
import json
import math
import pathlib
import subprocess
import sys
import tempfile

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

RADIUS_M, DENSITY, POISSON = 1.5e-3, 3600.0, 0.25
MODULI_PA = [1e7, 1e8, 1e9, 2e9, 1e10, 1e11, 3.8e11]
SPEEDS_M_PER_S = [0.1, 0.5, 2.0, 10.0, 50.0]
INTEGRATORS = ["forward_euler", "symplectic_euler", "velocity_verlet"]
# name -> interaction of the built-in law ("kn" is filled in for the linear law).
LAWS = {
    "hertz": {"normal": "hertz"},
    "hertz e=0.5": {"normal": "hertz", "restitution": 0.5},
    "hertz study": {"normal": "hertz", "incremental": True, "tangential": {"ratio": 0.2}, "friction": 0.2,
                    "damping": {"rule": "study"}},
    "linear": {"normal": "linear"},
    "linear e=0.5": {"normal": "linear", "restitution": 0.5},
}
COLOURS = {"forward_euler": "tab:red", "symplectic_euler": "tab:green", "velocity_verlet": "tab:blue"}


def hertz_stiffness(modulus, speed):
    """Tangent stiffness 2 E* sqrt(R* delta_max) of the head-on impact (Johnson 1985, sec. 11.4)."""
    e_star = modulus / (2.0 * (1.0 - POISSON ** 2))
    r_star = 0.5 * RADIUS_M
    m_star = 0.5 * DENSITY * 4.0 / 3.0 * math.pi * RADIUS_M ** 3
    delta = (15.0 * m_star * speed ** 2 / (16.0 * e_star * math.sqrt(r_star))) ** 0.4
    return 2.0 * e_star * math.sqrt(r_star * delta)


def scene(law, integrator, modulus, speed):
    interaction = dict(LAWS[law], between=["ball", "ball"])
    if interaction["normal"] == "linear":
        interaction["kn"] = hertz_stiffness(modulus, speed)
    x = RADIUS_M + 1e-4
    return {
        "time": {"dt": 1e-7, "duration": 1e-4, "integrator": integrator},
        "materials": {"ball": {"density": DENSITY, "youngs_modulus": modulus, "poisson_ratio": POISSON}},
        "interactions": [interaction],
        "particles": [
            {"id": 0, "material": "ball", "radius": RADIUS_M, "position": [-x, 0, 0], "velocity": [0.5 * speed, 0, 0]},
            {"id": 1, "material": "ball", "radius": RADIUS_M, "position": [x, 0, 0], "velocity": [-0.5 * speed, 0, 0]},
        ],
    }


def check(dem, workdir, key):
    law, integrator, modulus, speed = key
    path = pathlib.Path(workdir) / f"{abs(hash(key))}.json"
    path.write_text(json.dumps(scene(*key)))
    done = subprocess.run([dem, "check", "--json", str(path)], capture_output=True, text=True)
    if done.returncode not in (0, 2):  # 2: dem run would refuse dt = 1e-7 s, the report is still there
        sys.exit(f"dem check failed on {key}: {done.stderr}")
    case = json.loads(done.stdout)["cases"][0]
    nan = float("nan")
    return {
        "law": law, "integrator": integrator, "youngs_modulus_Pa": modulus, "impact_speed_m_per_s": speed,
        "limit_s": case["limit_s"] if case["limit_s"] is not None else nan,
        "oscillator_time_s": case["oscillator_time_s"], "oscillator_limit_s": case["oscillator_limit_s"] or nan,
        "contact_time_s": case["contact_time_s"] or nan, "rayleigh_time_s": case["rayleigh_time_s"],
        "damping_ratio": case["damping_ratio"], "max_overlap_fraction": case["max_overlap_m"] / RADIUS_M,
    }


def plot(rows, path):
    laws = list(LAWS)
    fig, axes = plt.subplots(2, len(laws), figsize=(4.0 * len(laws), 7.5), squeeze=False)
    for col, law in enumerate(laws):
        top, bottom = axes[0][col], axes[1][col]
        mine = [r for r in rows if r["law"] == law]
        for integrator in INTEGRATORS:
            for speed, style in ((0.1, ":"), (2.0, "-"), (50.0, "--")):
                pts = sorted((r["youngs_modulus_Pa"], r["limit_s"]) for r in mine
                             if r["integrator"] == integrator and r["impact_speed_m_per_s"] == speed and r["limit_s"] > 0)
                if pts:  # symplectic Euler under velocity Verlet: wider, so that it shows where they agree
                    wide = integrator == "symplectic_euler"
                    top.loglog(*zip(*pts), style, color=COLOURS[integrator], lw=4 if wide else 1.5,
                               alpha=0.5 if wide else 1.0, label=f"{integrator}, {speed:g} m/s" if col == 0 else None)
            pts = [(r["impact_speed_m_per_s"], r["limit_s"] / r["oscillator_time_s"]) for r in mine
                   if r["integrator"] == integrator and r["limit_s"] > 0]
            if pts:
                wide = integrator == "symplectic_euler"
                bottom.semilogx(*zip(*pts), "o", color=COLOURS[integrator], ms=11 if wide else 6, alpha=0.5,
                                label=integrator if col == 0 else None)
            bound = [r["oscillator_limit_s"] / r["oscillator_time_s"] for r in mine if r["integrator"] == integrator]
            if bound and np.isfinite(bound[0]):
                bottom.axhline(bound[0], color=COLOURS[integrator], ls=":", lw=1)
        at_2 = sorted((r["youngs_modulus_Pa"], r["contact_time_s"], r["rayleigh_time_s"]) for r in mine
                      if r["integrator"] == INTEGRATORS[0] and r["impact_speed_m_per_s"] == 2.0)
        e, tc, tr = zip(*at_2)
        top.loglog(e, tc, "k-", lw=2, alpha=0.4, label="Hertz/linear contact time, 2 m/s" if col == 0 else None)
        top.loglog(e, tr, "k-.", lw=1, label="Rayleigh time" if col == 0 else None)
        top.set_title(law)
        top.set_xlabel("Young's modulus E (Pa)")
        bottom.set_xlabel("impact speed (m/s)")
        bottom.set_ylim(0, 2.1)
        top.grid(True, which="both", alpha=0.3)
        bottom.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("largest stable dt (s)")
    axes[1][0].set_ylabel("omega_max dt_limit  (dotted: oscillator bound)")
    axes[0][0].legend(fontsize=6, loc="lower left")
    axes[1][0].legend(fontsize=7)
    fig.suptitle("Two 3 mm balls head-on: measured stability limit (dem check), R = 1.5 mm, rho = 3600 kg/m^3")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def summary(rows):
    """omega_max dt_limit per law and integrator (min-max over E and v), and the limit against t_c."""
    print("law, integrator: omega_max dt_limit (min..max), dt_limit / t_c (min..max), dt_limit / T_Rayleigh at 2 m/s "
          "(min..max over E), runs without a stable dt")
    for law in LAWS:
        for integrator in INTEGRATORS:
            mine = [r for r in rows if r["law"] == law and r["integrator"] == integrator]
            ok = [r for r in mine if r["limit_s"] > 0]
            a = [r["limit_s"] / r["oscillator_time_s"] for r in ok]
            tc = [r["limit_s"] / r["contact_time_s"] for r in ok]
            tr = [r["limit_s"] / r["rayleigh_time_s"] for r in ok if r["impact_speed_m_per_s"] == 2.0]
            none = [f"E={r['youngs_modulus_Pa']:g} v={r['impact_speed_m_per_s']:g}" for r in mine if not r["limit_s"] > 0]
            print(f"  {law:13s} {integrator:17s} {min(a):.3f}..{max(a):.3f} (median {np.median(a):.3f})   "
                  f"{min(tc):.4f}..{max(tc):.4f}   {min(tr):.3f}..{max(tr):.3f}   {', '.join(none) or '-'}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dem", nargs="?")
    parser.add_argument("out_dir", type=pathlib.Path, nargs="?")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--print-scene", metavar="LAW,INTEGRATOR,E,V",
                        help="print the scene of one point of the map (e.g. \"hertz study,forward_euler,2e9,2\") and stop")
    args = parser.parse_args()
    if args.print_scene:
        law, integrator, modulus, speed = args.print_scene.split(",")
        print(json.dumps(scene(law, integrator, float(modulus), float(speed)), indent=2))
        return
    if args.out_dir is None:
        parser.error("DEM_BINARY and OUT_DIR are required")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    keys = [(law, integrator, e, v) for law in LAWS for integrator in INTEGRATORS for e in MODULI_PA
            for v in SPEEDS_M_PER_S]
    with tempfile.TemporaryDirectory() as workdir, concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(lambda k: check(args.dem, workdir, k), keys))
    with open(args.out_dir / "stability_map.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    plot(rows, args.out_dir / "stability_map.png")
    summary(rows)


if __name__ == "__main__":
    main()

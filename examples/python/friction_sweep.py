#!/usr/bin/python3
"""A parameter study driven from Python: the collapse of aluminium bars (examples/aluminium_bars2d.yaml)
at three friction angles, the run-out of each deposit, and a plot of run-out against phi.

  /usr/bin/python3 examples/python/friction_sweep.py [--angles 15,19.8,30] [--dp 0.004] [--end-time 1]
                                                     [--out output/friction_sweep]

Writes OUT/runout.json (angle, run-out, core height, final kinetic energy per run) and OUT/runout.png.
Each run is one gsph.Solver built from the case file and a dict of overrides; the monitor prints a
line every 500 steps. Run it with PYTHONPATH=build/python from the source tree, or after
cmake --install with the installed module on the path.
"""
import argparse
import json
import os
import sys

import gsph

HERE = os.path.dirname(os.path.abspath(__file__))
CASE = os.path.join(HERE, "..", "aluminium_bars2d.yaml")


def run(phi, dp, end_time):
    opts = {"sph_dp": dp, "sph_end_time": end_time, "sph_output_interval": 0, "sph_monitor": 0,
            "bars_friction_angle": phi}
    s = gsph.Solver(CASE, options=opts)

    def progress(solver, step, t):
        if step % 500 == 0:
            print("  phi %5.1f deg  step %6d  t %.3f s  KE %.3e J" % (phi, step, t, solver.diagnostics()["kinetic_energy"]), flush=True)

    s.solve(monitor=progress)
    dep = s.deposit(dx=dp)  # columns one spacing wide, deposits counted from max(2 mm, dp): the summary's
    out = {"friction_angle_deg": phi, "runout": dep["runout"], "core_height": dep["core_height"],
           "kinetic_energy": s.diagnostics()["kinetic_energy"], "steps": s.step_number,
           "profile_x": dep["profile_x"].tolist(), "profile_h": dep["profile_h"].tolist()}
    s.destroy()
    return out


def plot(results, png, dp):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4), gridspec_kw={"width_ratios": [1, 1.6]})
    phi = [r["friction_angle_deg"] for r in results]
    a1.plot(phi, [r["runout"] for r in results], "o-", color="tab:blue")
    a1.set_xlabel("friction angle φ [°]")
    a1.set_ylabel("run-out [m]")
    a1.set_title("Run-out against φ (block 0.2 m × 0.1 m)")
    a1.grid(alpha=0.3)
    for r in results:
        a2.step(r["profile_x"], r["profile_h"], where="mid", label="φ = %g°" % r["friction_angle_deg"])
    a2.plot([0, 0.2, 0.2], [0.1, 0.1, 0], "k--", lw=1, label="initial block")
    a2.set_xlabel("x [m]")
    a2.set_ylabel("deposit height [m]")
    a2.set_title("Deposit profiles (dp = %g m)" % dp)
    a2.legend()
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--angles", default="15,19.8,30", help="friction angles [deg], comma separated")
    ap.add_argument("--dp", type=float, default=0.004, help="particle spacing [m]")
    ap.add_argument("--end-time", type=float, default=1.0, help="simulated time of each run [s]")
    ap.add_argument("--out", default=os.path.join("output", "friction_sweep"))
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    gsph.initialize([sys.argv[0]])
    results = []
    for phi in (float(v) for v in a.angles.split(",")):
        results.append(run(phi, a.dp, a.end_time))
        print("phi %5.1f deg: run-out %.4f m, core height %.4f m" % (phi, results[-1]["runout"], results[-1]["core_height"]), flush=True)
    with open(os.path.join(a.out, "runout.json"), "w") as fp:
        json.dump(results, fp, indent=1)
    plot(results, os.path.join(a.out, "runout.png"), a.dp)
    print("wrote %s and %s" % (os.path.join(a.out, "runout.json"), os.path.join(a.out, "runout.png")))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The seed's refinement study (Reyes Lopez, Roose & Recarey Morfa 2014, slides 20-22; REFERENCES.md
section 8) on GSPH's own cases: for each case a coarse run (dp), a fine run (dp/2) and dynamically
refined runs (coarse start, particles split where the criterion fires) at the seed's (eps, alpha)
and at GSPH's default. Prints per run the particle count at the end, steps, wall time, run-out and
the free-surface profile's largest difference from the fine run over the deposit relative to the
block height (the tops of the highest particles on columns of the coarse spacing, from the
final output), and at the end the closest solid pair over its h_ij and the share of solid pairs
closer than 2 h_ij/3, where the cubic spline's W'' < 0 (a clumping or pairing instability shows
there first). Also the pair-interaction throughput of each run, so that
the refined runs' cost per particle-step can be set beside the uniform ones'.

  bench/refine_study.py [--gsph build/gsph] [--cases bars,soil45] [--end-time 0.6] [--dp 0.004]
                        [--criterion strain --threshold 1e-4] [--threads 1] [--ranks 1]

Never fails on time; the numbers are for doc/validation.md and the issue's note.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASES = {"bars": ("aluminium_bars2d.yaml", "bars", 0.1), "soil45": ("soil_collapse2d.yaml", "soil", 0.1), "soil3d": ("soil_collapse3d.yaml", "soil", 0.1)}
SEED_POINTS = [(0.5, 0.5), (0.55, 0.5), (0.55, 0.6), (0.55, 0.7)]


def run(a, yaml, args, work):
    summ = os.path.join(work, "s.json")
    cmd = [a.gsph, "-options_file_yaml", os.path.join(ROOT, "examples", yaml), "-sph_output_interval", str(a.end_time), "-sph_output_format", "hdf5", "-sph_monitor", "0",
           "-sph_end_time", str(a.end_time), "-sph_summary", summ, "-sph_output_dir", work] + args
    if a.ranks > 1:
        cmd = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(a.ranks)] + cmd
    p = subprocess.run(cmd, env=dict(os.environ, OMP_NUM_THREADS=str(a.threads)), capture_output=True, text=True)
    if p.returncode:
        return None, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "exit %d" % p.returncode
    with open(summ) as fp:
        s = json.load(fp)
    s["pairs"] = pair_stats(work)
    return s, ""


def surface(d, width, dp):
    """The free surface of the final HDF5 output in d on columns of the given width: the top of the
    highest solid particle of each column, a particle's top being its centre plus half its own
    spacing (dp / 2^level with refinement). The same columns for every run of a case, so that a
    ragged toe of fine particles is seen as the coarse grid sees it."""
    import h5py
    h5 = sorted(f for f in os.listdir(os.path.join(d, "h5")) if f.endswith(".h5"))[-1]
    with h5py.File(os.path.join(d, "h5", h5), "r") as f:
        x = np.asarray(f["/particles/position"])
        kind = np.asarray(f["/particle_fields/kind"]).ravel()
        lev = np.asarray(f["/particle_fields/level"]).ravel() if "level" in f["/particle_fields"] else np.zeros(len(kind))
    s = kind == 2
    up = 2 if np.any(x[:, 2] != 0) else 1
    top = x[s, up] + 0.5 * dp * 0.5**lev[s]
    col = np.floor(x[s, 0] / width).astype(int)
    n = col.max() + 2
    hcol = np.zeros(n)
    np.maximum.at(hcol, col, top)
    return hcol


def profile_diff(s, ref, H):
    """max |h(x) - h_ref(x)| / H over the deposit (where either profile is above zero), both profiles
    interpolated linearly onto the coarser of the two column grids."""
    x, h = np.asarray(s["deposit"]["profile_x"]), np.asarray(s["deposit"]["profile_h"])
    xr, hr = np.asarray(ref["deposit"]["profile_x"]), np.asarray(ref["deposit"]["profile_h"])
    grid = x if len(x) <= len(xr) else xr
    a, b = np.interp(grid, x, h, left=0, right=0), np.interp(grid, xr, hr, left=0, right=0)
    m = (a > 0) | (b > 0)
    return float(np.max(np.abs(a - b)[m]) / H) if np.any(m) else 0.0


def pair_stats(d):
    """From the last HDF5 output in d: over solid pairs closer than the support (r < 2 h_ij,
    h_ij = (h_i + h_j)/2), the smallest r/h_ij and the share of pairs inside 2 h_ij/3, where the
    cubic spline's W'' < 0 (Swegle's instability in compression, the seed's slide 17)."""
    import h5py
    h5 = sorted(f for f in os.listdir(os.path.join(d, "h5")) if f.endswith(".h5"))[-1]
    with h5py.File(os.path.join(d, "h5", h5), "r") as f:
        x = np.asarray(f["/particles/position"])
        h = np.asarray(f["/particle_fields/h"]).ravel()
        kind = np.asarray(f["/particle_fields/kind"]).ravel()
    s = kind == 2
    x, h = x[s], h[s]
    rmin, inside, total = np.inf, 0, 0
    for i0 in range(0, len(x), 2000):
        dx = x[i0:i0 + 2000, None, :] - x[None, :, :]
        r = np.sqrt(np.sum(dx * dx, axis=2))
        hij = 0.5 * (h[i0:i0 + 2000, None] + h[None, :])
        q = r / hij
        m = (q < 2) & (r > 0)
        if np.any(m):
            rmin = min(rmin, float(q[m].min()))
        inside += int(np.count_nonzero(m & (q < 2.0 / 3.0)))
        total += int(np.count_nonzero(m))
    return rmin, inside / max(total, 1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gsph", default=os.path.join(ROOT, "build", "gsph"))
    ap.add_argument("--cases", default="bars,soil45")
    ap.add_argument("--end-time", type=float, default=0.6)
    ap.add_argument("--dp", type=float, default=0.004, help="the coarse spacing [m]; fine is dp/2")
    ap.add_argument("--criterion", default="strain", help="-<body>_refine of the refined runs")
    ap.add_argument("--threshold", type=float, default=1e-4, help="-<body>_refine_threshold (strain: the seed's eps_max on eps_xx^2 + eps_yy^2 + eps_zz^2)")
    ap.add_argument("--points", default="", help="eps:alpha,... (default: the seed's four and GSPH's default)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--extra", default="", help="more options of the refined runs, space separated (e.g. '-bars_refine_coarsen_speed 0.005')")
    ap.add_argument("--tag", default="", help="appended to the refined runs' labels")
    ap.add_argument("--keep", default="", help="keep each run's output and summary under this directory")
    ap.add_argument("--no-uniform", action="store_true", help="skip the coarse and fine runs (with --keep: read them from there)")
    a = ap.parse_args()
    points = [tuple(map(float, p.split(":"))) for p in a.points.split(",")] if a.points else SEED_POINTS + [None]
    for name in a.cases.split(","):
        yaml, body, H = CASES[name]
        print("== %s (%s): coarse dp %g m, fine %g m, refined: -%s_refine %s > %g, to t = %g s, %d thread(s), %d rank(s)" % (name, yaml, a.dp, a.dp / 2, body, a.criterion, a.threshold, a.end_time, a.threads, a.ranks))
        runs = [("coarse", ["-sph_dp", str(a.dp)]), ("fine", ["-sph_dp", str(a.dp / 2)])]
        for pt in points:
            ref = ["-sph_dp", str(a.dp), "-%s_refine" % body, a.criterion, "-%s_refine_threshold" % body, str(a.threshold)]
            if pt is not None:
                ref += ["-sph_refine_epsilon", str(pt[0]), "-sph_refine_alpha", str(pt[1])]
            ref += a.extra.split()
            runs.append(("refined %s%s" % ("(%g, %g)" % pt if pt else "default", a.tag), ref))
        res = {}
        with tempfile.TemporaryDirectory() as tmp:
            for k, (label, args) in enumerate(runs):
                w = os.path.join(a.keep or tmp, name, label.replace(" ", "_").replace("(", "").replace(")", "").replace(",", ""))
                if a.no_uniform and label in ("coarse", "fine"):
                    with open(os.path.join(w, "s.json")) as fp:
                        s = json.load(fp)
                    s["pairs"] = pair_stats(w)
                    res[label] = (s, "")
                    continue
                shutil.rmtree(w, ignore_errors=True)
                os.makedirs(w)
                s, err = run(a, yaml, args, w)
                res[label] = (s, err)
                print("  %s: %s" % (label, "%.1f s" % s["performance"]["wall_time"] if s else err))
                sys.stdout.flush()
            surf = {}
            for k, (label, args) in enumerate(runs):
                w = os.path.join(a.keep or tmp, name, label.replace(" ", "_").replace("(", "").replace(")", "").replace(",", ""))
                if res[label][0] is not None and os.path.isdir(os.path.join(w, "h5")):
                    surf[label] = surface(w, a.dp, a.dp / 2 if label == "fine" else a.dp)
        fine = res["fine"][0]
        print("%-24s %8s %7s %8s %9s %9s %9s %8s %9s %11s %s" % ("run", "N end", "steps", "wall s", "run-out", "d runout", "profile", "min r/h", "r<2h/3", "pairs/s", "(eps, alpha) / splits"))
        for label, (s, err) in res.items():
            if s is None:
                print("%-24s FAILED: %s" % (label, err))
                continue
            ro = s["deposit"]["runout"]
            dro = (ro - fine["deposit"]["runout"]) / fine["deposit"]["runout"] if fine else float("nan")
            if label in surf and "fine" in surf:
                u, v = surf[label], surf["fine"]
                m = max(len(u), len(v))
                u, v = np.pad(u, (0, m - len(u))), np.pad(v, (0, m - len(v)))
                pd = float(np.max(np.abs(u - v)) / H)
            else:
                pd = float("nan")
            rf = s.get("refinement")
            extra = "(%g, %g) %d splits, %d merges, by level %s" % (rf["epsilon"], rf["alpha"], rf["splits"], rf["merges"], rf["particles_by_level"]) if rf else ""
            print("%-24s %8d %7d %8.1f %9.4f %+8.2f%% %8.2f%% %8.3f %8.3f%% %11.3e %s" % (label, s["particles"], s["steps"], s["performance"]["wall_time"], ro, 100 * dro, 100 * pd,
                                                                      s["pairs"][0], 100 * s["pairs"][1], s["performance"]["pair_interactions_per_second"], extra))
        sys.stdout.flush()


if __name__ == "__main__":
    main()

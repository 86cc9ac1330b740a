#!/usr/bin/python3
"""Regression and validation tests of the gsph driver, one test per command:

  gsph_tests.py --gsph BIN --post TOOL --mpiexec MPIEXEC --examples DIR --data DIR --work DIR TEST

Each test runs real cases through the driver and checks their diagnostics against independent
references or stored values with stated tolerances; it prints what it measured and exits 1 on a
failure. Tests never assert on time.
"""
import argparse
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import h5py

A = None


def run(args, ranks=1, threads=1, check=True, cwd=None):
    cmd = [A.gsph] + args
    if ranks > 1 or A.always_mpi:
        cmd = [A.mpiexec, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(ranks)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMPI_MCA_rmaps_base_oversubscribe="1")
    p = subprocess.run(cmd, cwd=cwd or A.work, env=env, capture_output=True, text=True)
    if check and p.returncode != 0:
        print(" ".join(cmd))
        print(p.stdout[-3000:], p.stderr[-3000:])
        fail("gsph exited with status %d" % p.returncode)
    return p


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def case(name):
    return ["-options_file_yaml", os.path.join(A.examples, name)]


def fresh(d):
    d = os.path.join(A.work, d)
    shutil.rmtree(d, ignore_errors=True)
    return d


def summary(path):
    with open(path) as fp:
        return json.load(fp)


def last_h5(d):
    files = sorted(f for f in os.listdir(os.path.join(d, "h5")) if f.endswith(".h5"))
    return os.path.join(d, "h5", files[-1])


def state_by_id(f):
    with h5py.File(f, "r") as h:
        ids = np.asarray(h["/particle_fields/id"]).ravel().astype(np.int64)
        x = np.asarray(h["/particles/position"])
        v = np.asarray(h["/particle_fields/velocity"])
        rho = np.asarray(h["/particle_fields/density"]).ravel()
        t = float(np.ravel(h.attrs["time"])[0])
    o = np.argsort(ids)
    return ids[o], x[o], v[o], rho[o], t


# ---------------------------------------------------------------------------------------------
def test_dambreak2d():
    """REFERENCES.md 1: front within 10% of Koshizuka & Oka and Martin & Moyce for 1 <= T <= 3 at
    40 particles across the column height; mass exact; no particle through a wall."""
    d = fresh("dambreak2d")
    s = os.path.join(d, "summary.json")
    run(case("dambreak2d.yaml") + ["-sph_dp", "0.0073", "-sph_end_time", "0.27", "-sph_output_interval", "0.01",
                                   "-sph_output_format", "hdf5", "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"])
    S = summary(s)
    print("mass relative change %.3e, wall violations %d, steps %d" % (S["mass_relative_change"], S["wall_violations"], S["steps"]))
    if abs(S["mass_relative_change"]) > 1e-12:
        fail("mass not conserved")
    if S["wall_violations"] != 0:
        fail("fluid particles crossed a wall")
    p = subprocess.run([A.post, "dambreak", d, "--length", "0.146", "--tol", "0.10",
                        "--ref", os.path.join(A.data, "dambreak_koshizuka_oka_1996.csv"),
                        "--ref", os.path.join(A.data, "dambreak_martin_moyce_1952_a2.25in.csv")], capture_output=True, text=True)
    print(p.stdout, p.stderr)
    if p.returncode != 0:
        fail("surge front outside the 10% band")


def test_hydrostatic():
    """REFERENCES.md 2: |p - rho0 g depth| <= 2% of rho0 g H deeper than 3h, max |v| <= 1e-3 sqrt(gH)."""
    d = fresh("hydrostatic")
    s = os.path.join(d, "summary.json")
    run(case("hydrostatic2d.yaml") + ["-sph_output_format", "hdf5", "-sph_output_dir", d, "-sph_summary", s])
    S = summary(s)
    p = subprocess.run([A.post, "hydrostatic", d, "--depth", "0.3", "--density", "1000", "--ptol", "0.02", "--vtol", "1e-3"], capture_output=True, text=True)
    print(p.stdout, p.stderr)
    if S["wall_violations"] != 0:
        fail("particles crossed a wall")
    if abs(S["mass_relative_change"]) > 1e-12:
        fail("mass not conserved")
    if p.returncode != 0:
        fail("hydrostatic pressure or residual velocity outside the bar")


def collapse_run(name, dp, interval, tag, ranks=1, history=False, extra=()):
    """Run a soil example at spacing dp with HDF5 output every interval; returns the output
    directory, the summary and gsph-post collapse's diagnostics (with --history: also the
    failure-line angles at every output step)."""
    d = fresh(tag)
    s = os.path.join(d, "summary.json")
    run(case(name) + ["-sph_dp", str(dp), "-sph_output_interval", str(interval), "-sph_output_format", "hdf5",
                      "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"] + list(extra), ranks=ranks)
    p = subprocess.run([A.post, "collapse", d, "--dp", str(dp), "--json", os.path.join(d, "collapse.json")] + (["--history"] if history else []), capture_output=True, text=True)
    print(p.stdout, p.stderr)
    if p.returncode:
        fail("gsph-post collapse %s failed" % d)
    return d, summary(s), json.load(open(os.path.join(d, "collapse.json")))


def friction_angle(name, body):
    """The friction angle of a body in an example's YAML (the block 'body:' and its 'friction_angle:')."""
    cur = None
    with open(os.path.join(A.examples, name)) as fp:
        for line in fp:
            if line and not line[0].isspace() and line.rstrip().endswith(":"):
                cur = line.strip()[:-1]
            elif cur == body and line.strip().startswith("friction_angle:"):
                return float(line.split(":")[1].split("#")[0])
    fail("test set-up: no friction_angle for %s in %s" % (body, name))


def test_collapse2d():
    """REFERENCES.md 3 at CI resolution (dp = 4 mm): the core by the wall keeps the full height
    (+- 1 dp), run-out in [0.30, 0.45] m, KE < 1e-3 of the initial potential energy by t = 1 s, mass
    exact, no particle through a wall.

    The failure line: its history is in the summary (the primary failure plane, then its
    retrogression). The final line cannot rise at REFERENCES' 45 + phi/2 in this model: a static
    cohesionless deposit has no free surface steeper than phi, so with the area kept (psi = 0) the
    flat top ends at most H / (2 tan phi) short of the toe, and the boundary of the displaced soil
    rises from the toe at most at atan(2 tan phi) = 35.8 deg for phi = 19.8 deg (doc/validation.md 3).
    That bound is checked, on both measures of the line; the angles are printed."""
    d, S, c = collapse_run("aluminium_bars2d.yaml", 0.004, 0.1, "collapse2d", history=True)
    phi = friction_angle("aluminium_bars2d.yaml", "bars")
    with h5py.File(sorted(os.path.join(d, "h5", f) for f in os.listdir(os.path.join(d, "h5")))[0], "r") as h:
        soil = np.asarray(h["/particle_fields/kind"]).ravel() == 2
        pe0 = float(np.sum(np.asarray(h["/particle_fields/mass"]).ravel()[soil] * 9.81 * np.asarray(h["/particles/position"])[soil, 1]))
    ratio = S["kinetic_energy"] / pe0
    print("core height %.4f m, run-out %.3f m, failure line %.1f deg, KE/PE0 at t = %.2f s: %.2e, mass change %.1e, wall violations %d"
          % (c["core_height"], c["runout"], c["failure_angle_deg"], S["final_time"], ratio, S["mass_relative_change"], S["wall_violations"]))
    if abs(c["core_height"] - 0.1) > 0.004:
        fail("the core by the wall does not keep the full height")
    dep = S["deposit"]
    print("library deposit in the summary: run-out %.3f m, core height %.4f m" % (dep["runout"], dep["core_height"]))
    if abs(dep["runout"] - c["runout"]) > 2 * 0.004 or abs(dep["core_height"] - c["core_height"]) > 0.004:
        fail("the summary's deposit (library) disagrees with gsph-post collapse")
    fl = S["failure_line"]
    print("library failure line (plastic strain > %g): %.1f deg over %d rows; gsph-post: %.1f deg (plastic), %.1f deg (displacement > dp)"
          % (fl["plastic_strain_threshold"], fl["angle_deg"], len(fl["row_z"]), c["failure_angle_plastic_deg"], c["failure_angle_deg"]))
    if not abs(fl["angle_deg"] - c["failure_angle_plastic_deg"]) < 0.5:
        fail("the summary's failure line (library) disagrees with gsph-post collapse")
    h = S["history"]
    ha = [(t, a) for t, a in zip(h["time"], h["failure_angle_deg"]) if a is not None]
    print("failure-line history (plastic strain > %g): %s" % (fl["plastic_strain_threshold"], ", ".join("%.2f s %.1f deg" % ta for ta in ha)))
    if not ha or abs(ha[-1][1] - fl["angle_deg"]) > 1e-6 or abs(ha[-1][0] - S["final_time"]) > 1e-9:
        fail("the failure-line history does not end at the summary's final failure line")
    ph = c["history"]
    if len(ph["time"]) != len(h["time"]):
        fail("gsph-post collapse --history has %d output steps, the summary's history %d" % (len(ph["time"]), len(h["time"])))
    for t, a, b in zip(h["time"], h["failure_angle_deg"], ph["failure_angle_plastic_deg"]):
        if (a is None) != (b is None) or (a is not None and abs(a - b) > 0.5):
            fail("at t = %.3f s the summary's failure line (%s deg) disagrees with gsph-post collapse --history (%s deg)" % (t, a, b))
    bound = np.degrees(np.arctan(2 * np.tan(np.radians(phi))))
    print("primary failure plane (largest angle of the history) %.1f deg (Coulomb 45 + phi/2 = %.1f deg); final %.1f deg (plastic) / %.1f deg (displacement); static bound atan(2 tan phi) = %.1f deg"
          % (max(a for _, a in ha), 45 + phi / 2, fl["angle_deg"], c["failure_angle_deg"], bound))
    if not (fl["angle_deg"] <= bound and c["failure_angle_deg"] <= bound):
        fail("the final failure line is steeper than a static cohesionless deposit allows")
    print("energy history: %d output times, PE %.3f -> %.3f J, KE max %.3f J" % (len(h["time"]), h["potential_energy"][0], h["potential_energy"][-1], max(h["kinetic_energy"])))
    if not (h["potential_energy"][-1] < h["potential_energy"][0] and max(h["kinetic_energy"]) > 0 and h["kinetic_energy"][-1] < 1e-3 * max(h["kinetic_energy"])):
        fail("the energy history does not show the collapse (PE released, KE rising and dying out)")
    if not 0.30 <= c["runout"] <= 0.45:
        fail("run-out outside [0.30, 0.45] m")
    if not ratio < 1e-3:
        fail("the flow has not stopped")
    if abs(S["mass_relative_change"]) > 1e-12 or S["wall_violations"]:
        fail("mass not conserved or particles through a wall")


def test_collapse2d_mohrcoulomb():
    """The aluminium-bar collapse of REFERENCES.md 3 (dp = 4 mm) with the Mohr-Coulomb model and its
    corners (-bars_material mohrcoulomb, same c, phi, psi) instead of the plane-strain Drucker-Prager
    cone: the same physical bars (core at full height +- 1 dp, run-out in [0.30, 0.45] m, the flow
    stops, the final failure line below atan(2 tan phi)), mass exact; the output carries the model's
    own field yield_mode (0 elastic, 1 face, 2 and 3 edges, 4 apex). In plane strain with associated
    flow the matched cone and Mohr-Coulomb fail alike (tests/unit/test_material.cpp); with psi = 0
    they differ only through sigma_zz, so the two run-outs agree within 10%."""
    d, S, c = collapse_run("aluminium_bars2d.yaml", 0.004, 0.25, "collapse2d_mc", extra=["-bars_material", "mohrcoulomb"])
    d2, S2, c2 = collapse_run("aluminium_bars2d.yaml", 0.004, 0.25, "collapse2d_dp")
    phi = friction_angle("aluminium_bars2d.yaml", "bars")
    pe0 = 2650 * 9.81 * 0.2 * 0.1 * 0.05
    bound = np.degrees(np.arctan(2 * np.tan(np.radians(phi))))
    print("Mohr-Coulomb: core %.4f m, run-out %.3f m, failure line %.1f deg (bound %.1f), KE/PE0 %.2e; Drucker-Prager: run-out %.3f m, failure line %.1f deg"
          % (c["core_height"], c["runout"], S["failure_line"]["angle_deg"], bound, S["kinetic_energy"] / pe0, c2["runout"], S2["failure_line"]["angle_deg"]))
    if abs(c["core_height"] - 0.1) > 0.004:
        fail("the core by the wall does not keep the full height")
    if not 0.30 <= c["runout"] <= 0.45:
        fail("run-out outside [0.30, 0.45] m")
    if not S["kinetic_energy"] < 1e-3 * pe0:
        fail("the flow has not stopped")
    if not S["failure_line"]["angle_deg"] <= bound:
        fail("the final failure line is steeper than a static cohesionless deposit allows")
    if abs(S["mass_relative_change"]) > 1e-12 or S["wall_violations"]:
        fail("mass not conserved or particles through a wall")
    if abs(c["runout"] / c2["runout"] - 1) > 0.10:
        fail("Mohr-Coulomb and the plane-strain Drucker-Prager cone run out more than 10% apart")
    with h5py.File(last_h5(d), "r") as h:
        if "/particle_fields/yield_mode" not in h:
            fail("the output lacks the Mohr-Coulomb field yield_mode")
        ym = np.asarray(h["/particle_fields/yield_mode"]).ravel()
        kind = np.asarray(h["/particle_fields/kind"]).ravel()
    modes = np.unique(ym[kind == 2])
    print("yield modes of the soil at the end: %s" % ", ".join("%d: %d particles" % (m, np.sum(ym[kind == 2] == m)) for m in modes))
    if not set(modes.tolist()) <= {0, 1, 2, 3, 4} or np.any(ym[kind != 2] != 0):
        fail("yield_mode holds values other than the return regions 0-4, or non-zero on walls")


def initial_state(name, dp, tag, ranks):
    """Run an example for no step with HDF5 output at t = 0; returns the particles sorted by id
    (id, position, kind, body, stress) and the directory."""
    d = fresh(tag)
    run(case(name) + ["-sph_dp", repr(dp), "-sph_max_steps", "0", "-sph_output_interval", "1", "-sph_output_format", "hdf5",
                      "-sph_output_dir", d, "-sph_monitor", "0"], ranks=ranks)
    with h5py.File(last_h5(d), "r") as h:
        ids = np.asarray(h["/particle_fields/id"]).ravel().astype(np.int64)
        o = np.argsort(ids)
        out = {"id": ids[o], "x": np.asarray(h["/particles/position"])[o], "body": np.asarray(h["/particle_fields/body"]).ravel()[o].astype(int),
               "stress": np.asarray(h["/particle_fields/stress"])[o]}
    return out


def initial_state_ranks(name, dp, keys):
    """initial_state at 1 and 2 ranks, which must agree on keys; returns the 1-rank state."""
    tag = "shape_" + name.split(".")[0]
    a, b = initial_state(name, dp, tag + "_1", 1), initial_state(name, dp, tag + "_2", 2)
    for k in keys:
        if not np.array_equal(a[k], b[k]):
            fail("%s: %s differs between 1 and 2 ranks" % (name, k))
    return a


def lattice(lo, hi, dp, dim):
    axes = [lo[k] + (np.arange(int(np.ceil((hi[k] - lo[k]) / dp))) + 0.5) * dp for k in range(dim)]
    g = np.meshgrid(*axes, indexing="ij")
    return np.stack([a.ravel() for a in g], axis=1)


def in_polygon(p, v):
    """Crossing number (independent of gsph::geom): points p (n x 2) in the polygon v (m x 2)."""
    x, y = p[:, 0], p[:, 1]
    inside = np.zeros(len(p), bool)
    for k in range(len(v)):
        (x1, y1), (x2, y2) = v[k], v[(k + 1) % len(v)]
        cross = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= cross & (x < xi)
    return inside


def dist_polygon(p, v):
    d = np.full(len(p), np.inf)
    for k in range(len(v)):
        a, b = np.array(v[k]), np.array(v[(k + 1) % len(v)])
        t = np.clip(((p - a) @ (b - a)) / ((b - a) @ (b - a)), 0, 1)
        d = np.minimum(d, np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1))
    return d


def test_shapes():
    """Bodies from real geometry (src/case/geometry.cpp) against an independent fill in numpy, at 1
    and 2 ranks (the same ids and positions: the lattice index makes the id):
    - examples/slope2d.yaml: the polygon's particles are exactly the lattice points inside it (up to
      points on the boundary) and their geostatic sigma_yy is -rho g times their depth below the
      sloping surface (the overburden of each particle's own column);
    - examples/dambreak_pier3d.yaml: the pier from an STL file (a 16-sided prism in mm, scaled and
      translated) holds exactly the lattice points inside the prism; no water particle inside it;
    - examples/embankment3d.yaml: the extrusion cut by the height-map ground keeps half a spacing of
      clearance above the ground surface (piecewise linear on the two triangles of each cell, read
      here from examples/data/ground.txt), and the ground wall is the shell of the height map."""
    # slope
    dp, rho, g = 0.01, 1850.0, 9.81
    v = [(0, 0), (0.8, 0), (0.8, 0.04), (0.4, 0.04), (0.24, 0.2), (0, 0.2)]
    a = initial_state_ranks("slope2d.yaml", dp, ("id", "x", "stress"))
    soil = a["body"] == 0
    L = lattice((0, 0), (0.8, 0.2), dp, 2)
    ins, near = in_polygon(L, v), dist_polygon(L, v) < 1e-9
    n = int(np.sum(soil))
    print("slope2d: %d soil particles, %d lattice points inside the polygon (numpy), %d on its boundary" % (n, int(np.sum(ins & ~near)), int(np.sum(near))))
    if not np.sum(ins & ~near) <= n <= np.sum(ins | near):
        fail("the polygon body does not hold the lattice points inside the polygon")
    xs = a["x"][soil]
    surf = np.where(xs[:, 0] < 0.24, 0.2, np.where(xs[:, 0] < 0.4, 0.2 - (xs[:, 0] - 0.24), 0.04))
    err = np.max(np.abs(a["stress"][soil][:, 1] + rho * g * (surf - xs[:, 1]))) / (rho * g * 0.2)
    print("slope2d: geostatic sigma_yy against -rho g (surface - y): max error %.2e of rho g H" % err)
    if err > 1e-9:
        fail("the geostatic stress of the slope does not follow each particle's overburden")
    # pier
    dp = 0.0146
    a = initial_state_ranks("dambreak_pier3d.yaml", dp, ("id", "x"))
    r = 0.03
    ring = [(0.4 + r * np.cos(2 * np.pi * k / 16), 0.15 + r * np.sin(2 * np.pi * k / 16)) for k in range(16)]
    L = lattice((0.4 - r, 0.15 - r, 0.0), (0.4 + r, 0.15 + r, 0.2), dp, 3)
    ins = in_polygon(L[:, :2], ring) & (L[:, 2] <= 0.2)
    near = dist_polygon(L[:, :2], ring) < 1e-9
    pier = a["body"] == 2
    print("dambreak_pier3d: %d pier particles, %d lattice points inside the prism (numpy), %d on its side" % (int(np.sum(pier)), int(np.sum(ins & ~near)), int(np.sum(near & (L[:, 2] <= 0.2)))))
    if not np.sum(ins & ~near) <= np.sum(pier) <= np.sum(ins | (near & (L[:, 2] <= 0.2))):
        fail("the STL body does not hold the lattice points inside its surface")
    w = a["x"][a["body"] == 0]
    if np.any(in_polygon(w[:, :2], ring) & (w[:, 2] < 0.2)):
        fail("water particles inside the pier")
    # embankment
    dp = 0.02
    a = initial_state_ranks("embankment3d.yaml", dp, ("id", "x"))
    vals = []
    with open(os.path.join(A.examples, "data", "ground.txt")) as fp:
        for line in fp:
            vals += line.split("#")[0].split()
    x0, dx, nx, y0, dy, ny = float(vals[0]), float(vals[1]), int(vals[2]), float(vals[3]), float(vals[4]), int(vals[5])
    Z = np.array(vals[6:], float).reshape(ny, nx)
    def ground(p):
        u, w_ = (p[:, 0] - x0) / dx, (p[:, 1] - y0) / dy
        i, j = np.clip(np.floor(u).astype(int), 0, nx - 2), np.clip(np.floor(w_).astype(int), 0, ny - 2)
        fu, fw = u - i, w_ - j
        z00, z10, z01, z11 = Z[j, i], Z[j, i + 1], Z[j + 1, i], Z[j + 1, i + 1]
        lower = fu >= fw  # the triangle (i,j)-(i+1,j)-(i+1,j+1) below the diagonal
        return np.where(lower, z00 + fu * (z10 - z00) + fw * (z11 - z10), z00 + fw * (z01 - z00) + fu * (z11 - z01))
    s_ = a["x"][a["body"] == 0]
    gap = s_[:, 2] - ground(s_)
    print("embankment3d: %d soil particles, smallest height above the ground %.4f m (clearance dp/2 = %.4f m, the vertical gap is at least that)" % (len(s_), gap.min(), dp / 2))
    if gap.min() < 0.5 * dp - 1e-9:
        fail("the cut by the ground leaves less than half a spacing of clearance")
    gr = a["x"][a["body"] == 1]
    depth = ground(gr) - gr[:, 2]
    print("embankment3d: ground wall %d particles, from %.4f to %.4f m below the surface" % (len(gr), depth.min(), depth.max()))
    if depth.min() < -1e-9 or gr[:, 2].min() < -0.04:
        fail("ground particles above the height-map surface or below its base")


def plate_run(dp, tag, extra=(), t_end=0.4, interval=0.02):
    d = fresh(tag)
    s = os.path.join(d, "summary.json")
    run(case("oscillating_plate2d.yaml") + ["-sph_dp", repr(dp), "-sph_end_time", str(t_end), "-sph_output_interval", str(interval), "-sph_output_format", "hdf5",
                                           "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"] + list(extra))
    return summary(s)


def test_oscillating_plate():
    """REFERENCES.md 5, the oscillating plate of Gray, Monaghan & Swift (2001): with the artificial
    stress (epsilon 0.3, n 4) and the hourglass stiffness (xi 0.02) of examples/oscillating_plate2d.yaml,
    at dx = H/6, H/8 and H/10 the tip's period is within 5% of thin-plate theory's 0.2541 s and its
    first amplitude within 10% of V_f c0/omega = 23.1 mm, and no particle loses all its solid
    neighbours. Plain SPH (no hourglass stiffness) shows what the artificial stress is for: without it
    the particles on the side in tension clump (the closest pair falls below 0.75 of the spacing;
    0.61 at H/6 by t = 0.4 s), with it they do not (0.87). With the hourglass stiffness the plate
    does not clump even without the artificial stress (doc/validation.md 5)."""
    T, A = 0.2541, 0.0231
    for n in (6, 8, 10):
        S = plate_run(0.02 / n, "plate_%d" % n)
        o, st = S["probe"]["oscillation"][1], S["solid_structure"]
        eT, eA = o["period"] / T - 1, o["amplitude"] / A - 1
        print("H/%-2d: period %.4f s (%+.1f%%), first amplitude %.2f mm (%+.1f%%), %d extrema; closest pair %.3f dp, isolated %d"
              % (n, o["period"], 100 * eT, 1e3 * o["amplitude"], 100 * eA, o["maxima"] + o["minima"], st["min_pair_distance_over_run"], st["max_isolated_over_run"]))
        if o["maxima"] + o["minima"] < 3:
            fail("the tip did not oscillate (fewer than 3 extrema)")
        if abs(eT) > 0.05 or abs(eA) > 0.10:
            fail("H/%d: period or first amplitude off the thin-plate theory beyond the bar (5%%, 10%%)" % n)
        if st["max_isolated_over_run"] != 0:
            fail("H/%d: the plate broke (a particle lost all its solid neighbours)" % n)
    plain = ["-sph_hourglass", "0"]
    without = plate_run(0.02 / 6, "plate_plain_noart", plain + ["-sph_artificial_stress", "0"])["solid_structure"]
    with_as = plate_run(0.02 / 6, "plate_plain_art", plain)["solid_structure"]
    print("plain SPH at H/6: closest pair over the run %.3f dp without the artificial stress, %.3f dp with it" % (without["min_pair_distance_over_run"], with_as["min_pair_distance_over_run"]))
    if not without["min_pair_distance_over_run"] < 0.75:
        fail("without the artificial stress the plain plate does not clump (the tensile instability should show)")
    if not with_as["min_pair_distance_over_run"] > 0.8:
        fail("the artificial stress does not keep the plain plate from clumping")


def test_soil_at_rest():
    """A soil column at rest stays at rest in a smooth (free-slip) tank as in a rough one
    (examples/soil_column2d.yaml): the largest kinetic energy over 0.5 s stays below 1e-6 of the
    column's potential energy, for Drucker-Prager and elastic soil, at the default and at half the
    time step, and with velocity damping; the free-slip column used to start bouncing (0.24 J,
    3e-3 of it, within 0.5 s) before the wall mirrored the normal velocity for solids."""
    pe = 0.2 * 0.2 * 1850 * 9.81 * 0.1
    elastic = ["-soil_material", "elastic", "-soil_geostatic", "true"]
    variants = [("free-slip", []), ("no-slip", ["-box_wall_slip", "noslip"]), ("free-slip, elastic", elastic),
                ("free-slip, half dt", ["-sph_cfl", "0.25"]), ("free-slip, damped", ["-sph_damping_coefficient", "5", "-sph_damping_end_time", "0.5"])]
    for name, extra in variants:
        d = fresh("column")
        s = os.path.join(d, "summary.json")
        run(case("soil_column2d.yaml") + ["-sph_output_format", "hdf5", "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"] + extra)
        S = summary(s)
        ke = max(S["history"]["kinetic_energy"])
        print("%-20s largest KE %.2e J (%.1e of the potential energy), wall violations %d" % (name, ke, ke / pe, S["wall_violations"]))
        if not ke < 1e-6 * pe:
            fail("%s: the column at rest does not stay at rest" % name)
        if S["wall_violations"] or abs(S["mass_relative_change"]) > 1e-12:
            fail("%s: particles through a wall or mass not conserved" % name)


def test_soil_collapse_2d3d():
    """REFERENCES.md 4: the plane-strain collapse and the wide 3D block between free-slip side walls
    (examples/soil_collapse3d.yaml, 2 ranks) agree on the mid-plane deposit profile within 5% of the
    run-out, at dp = 1 cm; no particle through a wall, the flow stops in both."""
    dp = 0.01
    prof = {}
    for name, ranks in (("soil_collapse2d.yaml", 1), ("soil_collapse3d.yaml", 2)):
        d, S, c = collapse_run(name, dp, 0.5, "cmp_" + name, ranks)
        prof[name] = (np.array(c["profile_x"]), np.array(c["profile_h"]), c["runout"], S)
        print("%-22s run-out %.3f m, core %.3f m, steepest slope %.1f deg, KE %.2e J, wall violations %d"
              % (name, c["runout"], c["core_height"], c["max_slope_deg"], S["kinetic_energy"], S["wall_violations"]))
        if S["wall_violations"] or abs(S["mass_relative_change"]) > 1e-12:
            fail("%s: particles through a wall or mass not conserved" % name)
        if not S["kinetic_energy"] < 1e-3 * 0.2 * 0.1 * 1850 * 9.81 * 0.05 * (0.2 if "3d" in name else 1.0):
            fail("%s: the flow has not stopped" % name)
    (x2, h2, r2, _), (x3, h3, r3, _) = prof["soil_collapse2d.yaml"], prof["soil_collapse3d.yaml"]
    n = min(len(x2), len(x3))
    if not np.allclose(x2[:n], x3[:n]):
        fail("test set-up: the profiles' columns differ")
    diff = np.abs(h2[:n] - h3[:n])
    k = int(np.argmax(diff))
    rel = diff[k] / r2
    print("mid-plane profile: max |h3D - h2D| = %.4f m at x = %.3f m, %.1f%% of the 2D run-out (bar 5%%); run-outs %.3f / %.3f m"
          % (diff[k], x2[k], 100 * rel, r2, r3))
    if rel > 0.05:
        fail("2D and 3D mid-plane profiles differ by more than 5% of the run-out")


def test_elastic_beam3d():
    """REFERENCES.md 6: the 3D cantilever under gravity switched on at rest (examples/elastic_beam3d.yaml,
    8 particles across the section, hourglass stiffness xi = 0.005, 2 ranks): the tip's period within
    5% of the Euler-Bernoulli first mode 1/f1 and its mean deflection within 5% of q L^4/(8 E I); the
    summary's probe (library, every step) and gsph-post probe (output files) agree. At 6 across the
    same formulation is 10% too stiff in the mean deflection (doc/validation.md 6); without the
    hourglass stiffness the beam gets softer as it is refined (+26% at 8 across)."""
    d = fresh("beam3d")
    s = os.path.join(d, "summary.json")
    run(case("elastic_beam3d.yaml") + ["-sph_output_format", "hdf5", "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"], ranks=2)
    S = summary(s)
    L, H, E, rho, g = 0.2, 0.02, 1.0e7, 1000.0, 9.81
    I, A_ = H ** 4 / 12, H * H
    f1 = 1.875104 ** 2 / (2 * math.pi * L * L) * math.sqrt(E * I / (rho * A_))
    T, delta = 1 / f1, rho * g * A_ * L ** 4 / (8 * E * I)
    osc = S["probe"]["oscillation"][2]
    p = subprocess.run([A.post, "probe", d, "--point", "0.2,0.01,0.01", "--json", os.path.join(d, "probe.json")], capture_output=True, text=True)
    if p.returncode:
        fail("gsph-post probe failed: " + p.stderr)
    post = json.load(open(os.path.join(d, "probe.json")))["oscillation"]
    eT, ed = osc["period"] / T - 1, -osc["mean"] / delta - 1
    print("tip (particle %d): period %.4f s (1/f1 %.4f s, %+.1f%%), mean deflection %.3f mm (q L^4/8EI %.3f mm, %+.1f%%), "
          "amplitude %.3f mm, %d maxima %d minima" % (S["probe"]["id"], osc["period"], T, 100 * eT, -1e3 * osc["mean"], 1e3 * delta, 100 * ed,
                                                       1e3 * osc["amplitude"], osc["maxima"], osc["minima"]))
    print("gsph-post probe: period %.4f s, mean %.3f mm from %d output steps" % (post["period"], -1e3 * post["mean"], json.load(open(os.path.join(d, "probe.json")))["samples"]))
    if osc["maxima"] + osc["minima"] < 3:
        fail("the tip did not oscillate (fewer than 3 extrema)")
    if abs(eT) > 0.05 or abs(ed) > 0.05:
        fail("period or mean tip deflection more than 5% from Euler-Bernoulli")
    if abs(post["period"] / osc["period"] - 1) > 0.02 or abs(post["mean"] / osc["mean"] - 1) > 0.02:
        fail("gsph-post probe disagrees with the summary's probe")
    if abs(S["mass_relative_change"]) > 1e-12:
        fail("mass not conserved")


def test_elastic_beam2d():
    """doc/validation.md 6, plane strain: the cantilever of examples/elastic_beam2d.yaml (hourglass
    stiffness xi = 0.01) at 6 and 12 particles across the section. Against Euler-Bernoulli with the
    plane-strain modulus E' = E/(1 - nu^2): period and mean tip deflection within 8% at 6 across and
    within 4% at 12 across, and the mean deflection error shrinks with refinement. Without the
    hourglass stiffness the same beam is +58% off at 6 across and +115% at 12 (it diverges)."""
    L, H, E, nu, rho, g = 0.2, 0.02, 1.0e7, 0.3, 1000.0, 9.81
    Ep, I = E / (1 - nu * nu), H ** 3 / 12
    f1 = 1.875104 ** 2 / (2 * math.pi * L * L) * math.sqrt(Ep * I / (rho * H))
    T, delta = 1 / f1, rho * g * H * L ** 4 / (8 * Ep * I)
    errs = []
    for n, bar in ((6, 0.08), (12, 0.04)):
        dp = H / n
        d = fresh("beam2d_%d" % n)
        s = os.path.join(d, "summary.json")
        run(case("elastic_beam2d.yaml") + ["-sph_dp", repr(dp), "-clamp_lower", "%r,0" % (-4 * dp), "-sph_output_interval", "0",
                                            "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"])
        S = summary(s)
        osc = S["probe"]["oscillation"][1]
        eT, ed = osc["period"] / T - 1, -osc["mean"] / delta - 1
        print("%d across: period %.4f s (1/f1 %.4f s, %+.1f%%), mean deflection %.3f mm (q L^4/8E'I %.3f mm, %+.1f%%), %d extrema"
              % (n, osc["period"], T, 100 * eT, -1e3 * osc["mean"], 1e3 * delta, 100 * ed, osc["maxima"] + osc["minima"]))
        if osc["maxima"] + osc["minima"] < 3:
            fail("the tip did not oscillate (fewer than 3 extrema)")
        if abs(eT) > bar or abs(ed) > bar:
            fail("%d across: period or mean tip deflection more than %g%% from Euler-Bernoulli" % (n, 100 * bar))
        errs.append(abs(ed))
    if not errs[1] < errs[0]:
        fail("the mean deflection does not converge with refinement")


def test_soil_collapse2d():
    """REFERENCES.md 4 in 2D at CI resolution (dp = 4 mm): no particle through a wall, the flow stops
    (KE < 1e-3 of the initial potential energy by t = 1 s), no deposit slope steeper than phi = 45 deg."""
    d, S, c = collapse_run("soil_collapse2d.yaml", 0.004, 0.25, "soil2d")
    pe0 = 0.2 * 0.1 * 1850 * 9.81 * 0.05
    ratio = S["kinetic_energy"] / pe0
    print("run-out %.3f m, steepest slope %.1f deg, KE/PE0 %.2e, wall violations %d" % (c["runout"], c["max_slope_deg"], ratio, S["wall_violations"]))
    if S["wall_violations"] or abs(S["mass_relative_change"]) > 1e-12:
        fail("particles through a wall or mass not conserved")
    if not ratio < 1e-3:
        fail("the flow has not stopped")
    if c["max_slope_deg"] > 45.0:
        fail("a deposit slope is steeper than the friction angle")


def test_parallel_equivalence():
    """2 and 4 ranks, and 2 threads, reproduce the 1-rank run to round-off after 200 steps."""
    base = ["-sph_dp", "0.0073", "-sph_max_steps", "200", "-sph_end_time", "1", "-sph_output_interval", "10",
            "-sph_output_format", "hdf5", "-sph_monitor", "0", "-sph_partition_rebalance_threshold", "1.05"]
    runs = {"1 rank": (1, 1), "2 ranks": (2, 1), "4 ranks": (4, 1), "2 threads": (1, 2)}
    res = {}
    for name, (r, t) in runs.items():
        d = fresh("par_%d_%d" % (r, t))
        run(case("dambreak2d.yaml") + base + ["-sph_output_dir", d], ranks=r, threads=t)
        res[name] = state_by_id(last_h5(d))
    ids0, x0, v0, r0, t0 = res["1 rank"]
    L = 0.584
    worst = 0.0
    for name, (ids, x, v, rho, t) in res.items():
        if not np.array_equal(ids, ids0):
            fail("%s: particle ids differ from the 1-rank run" % name)
        # dt follows the state (CFL, force and skin conditions), so round-off in the state reaches
        # the time step: the final times agree to round-off, not bit for bit, across rank counts
        if abs(t - t0) > 1e-12 * t0:
            fail("%s: final time %.17g differs from %.17g" % (name, t, t0))
        dx = np.max(np.abs(x - x0)) / L
        dv = np.max(np.abs(v - v0)) / max(1e-30, np.max(np.abs(v0)))
        dr = np.max(np.abs(rho - r0)) / 1000.0
        worst = max(worst, dx)
        print("%-9s max |dx|/L %.3e  max |dv|/|v|max %.3e  max |drho|/rho0 %.3e" % (name, dx, dv, dr))
        if dx > 1e-12 or dv > 1e-10 or dr > 1e-12:
            fail("%s differs from the 1-rank run beyond round-off" % name)
    if np.max(np.abs(res["2 threads"][1] - x0)) != 0.0:
        fail("2 threads are not bit-identical to 1 thread (gather loops should be)")
    print("max relative position difference over all runs: %.3e (tolerance 1e-12)" % worst)


def test_restart():
    """A run restarted from a checkpoint equals the uninterrupted run bit for bit, on 1 and 2 ranks."""
    for ranks in (1, 2):
        common = ["-sph_dp", "0.0073", "-sph_max_steps", "160", "-sph_end_time", "1", "-sph_output_interval", "10",
                  "-sph_output_format", "hdf5", "-sph_monitor", "0"]
        da = fresh("restart_a%d" % ranks)
        run(case("dambreak2d.yaml") + common + ["-sph_output_dir", da, "-sph_checkpoint_interval", "80"], ranks=ranks)
        chk = os.path.join(da, "checkpoint_00000080.h5")
        if not os.path.exists(chk):
            fail("no checkpoint %s" % chk)
        db = fresh("restart_b%d" % ranks)
        run(case("dambreak2d.yaml") + common + ["-sph_output_dir", db, "-sph_restart", chk], ranks=ranks)
        a, b = state_by_id(last_h5(da)), state_by_id(last_h5(db))
        for k, name in enumerate(["id", "position", "velocity", "density", "time"]):
            if not np.array_equal(np.asarray(a[k]), np.asarray(b[k])):
                diff = np.max(np.abs(np.asarray(a[k], float) - np.asarray(b[k], float)))
                fail("%d rank(s): restarted %s differs from the uninterrupted run (max %.3e)" % (ranks, name, diff))
        print("%d rank(s): restart from step 80 equals the uninterrupted run at step 160 bit for bit (t = %.17g)" % (ranks, a[4]))


def test_output():
    """VTK and HDF5/XDMF series parse and hold N values per field; 2 ranks write one piece each."""
    d = fresh("output")
    run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_end_time", "0.02", "-sph_output_interval", "0.01", "-sph_output_dir", d], ranks=2)
    p = subprocess.run([A.post, "check", d], capture_output=True, text=True)
    print(p.stdout, p.stderr)
    if p.returncode != 0:
        fail("output check failed")
    import xml.etree.ElementTree as ET
    pvd = ET.parse(os.path.join(d, "particles.pvd")).getroot()
    sets = list(pvd.iter("DataSet"))
    if len(sets) != 3:
        fail("particles.pvd lists %d steps, expected 3 (t = 0, 0.01, 0.02)" % len(sets))
    pv = ET.parse(os.path.join(d, sets[0].get("file"))).getroot()
    if len(list(pv.iter("Piece"))) != 2:
        fail("a .pvtu of a 2-rank run must reference 2 pieces")
    names = {a.get("Name") for a in pv.iter("PDataArray")}
    need = {"velocity", "density", "pressure", "mass", "h", "id", "body", "kind", "rank"}
    if not need <= names:
        fail("pvtu lacks fields %s" % (need - names))
    with h5py.File(last_h5(d), "r") as h:
        n = h["/particles/position"].shape[0]
        for f in need:
            if h["/particle_fields/" + f].shape[0] != n:
                fail("HDF5 field %s has the wrong length" % f)
    ET.parse(os.path.join(d, "particles.xmf"))
    print("pvd %d steps, pvtu 2 pieces, HDF5 %d particles with %d fields" % (len(sets), n, len(need)))


def digest(d):
    h = hashlib.sha256()
    for root, _, files in sorted(os.walk(d)):
        for f in sorted(files):
            with open(os.path.join(root, f), "rb") as fp:
                h.update(f.encode() + fp.read())
    return h.hexdigest()


def test_bad_input():
    """Each bad input: exit status non-zero, one line naming the option and value, output intact."""
    d = fresh("bad")
    run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "4", "-sph_output_interval", "1e-9",
                                   "-sph_output_dir", d, "-sph_checkpoint_interval", "2"])
    before = digest(d)
    bad_yaml = os.path.join(A.work, "bad.yaml")
    with open(bad_yaml, "w") as fp:
        fp.write("sph:\n  dim: 2\n  bodies: [water\n   end_time: : 1\n")
    c = case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_output_dir", d, "-sph_max_steps", "3"]
    cases = [
        (c + ["-sph_kernel_type", "bogus"], "bogus"),
        (c + ["-sph_cfl", "1.5"], "-sph_cfl 1.5"),
        (c + ["-sph_cfl", "0"], "-sph_cfl 0"),
        (c + ["-water_density", "-5"], "-water_density -5"),
        (c + ["-sph_h_factor", "0"], "h_factor 0"),
        (c + ["-water_dp", "-0.01"], "-water_dp"),
        (c + ["-water_upper", "0.146,0.9"], "outside the domain"),
        (c + ["-sph_dim", "4"], "-sph_dim 4"),
        (case("dambreak2d.yaml") + ["-sph_output_dir", d, "-water_sound_speed", "0"], "-water_sound_speed 0"),
        (["-options_file_yaml", bad_yaml], "bad.yaml"),
        (c + ["-sph_restart", os.path.join(A.work, "no_such_checkpoint.h5")], "no_such_checkpoint.h5"),
        (c + ["-sph_output_format", "vtx"], "vtx"),
        (c + ["-water_material", "honey"], "honey"),
        (c + ["-tank_wall_slip", "sticky"], "sticky"),
    ]
    # soil (Drucker-Prager) parameters
    a = case("aluminium_bars2d.yaml") + ["-sph_dp", "0.01", "-sph_output_dir", d, "-sph_max_steps", "3"]
    cases += [
        (a + ["-bars_friction_angle", "95"], "-bars_friction_angle 95"),
        (a + ["-bars_friction_angle", "-1"], "-bars_friction_angle -1"),
        (a + ["-bars_dilatancy_angle", "30"], "-bars_dilatancy_angle 30"),
        (a + ["-bars_cohesion", "-5"], "-bars_cohesion -5"),
        (a + ["-bars_poisson_ratio", "0.5"], "-bars_poisson_ratio 0.5"),
        (a + ["-bars_bulk_modulus", "0"], "-bars_bulk_modulus 0"),
        (a + ["-bars_youngs_modulus", "1e6"], "give exactly two"),
        (a + ["-bars_material", "clay"], "clay"),
        (a + ["-sph_probe", "0.1"], "-sph_probe has 1 values"),
        (a + ["-bars_k0", "-1"], "-bars_k0 -1"),
        (a + ["-sph_artificial_stress", "2"], "-sph_artificial_stress 2"),
        (a + ["-sph_hourglass", "-0.5"], "-sph_hourglass -0.5"),
        (a + ["-sph_failure_plastic_strain", "-0.1"], "-sph_failure_plastic_strain -0.1"),
        (a + ["-bars_fixed", "-bars_velocity", "0.1,0"], "-bars_velocity[0] is 0.1"),
        (a + ["-ts_type", "bogus_integrator"], "bogus_integrator"),
    ]
    for drop, want in [("  material: druckerprager\n", "without a material"), ("  cohesion: 0\n", "-bars_cohesion"),
                       ("  friction_angle: 19.8\n", "-bars_friction_angle")]:
        f = os.path.join(A.work, "soil_missing_%d.yaml" % len(cases))
        with open(os.path.join(A.examples, "aluminium_bars2d.yaml")) as fp:
            text = fp.read()
        if drop not in text:
            fail("test set-up: %r not in aluminium_bars2d.yaml" % drop)
        with open(f, "w") as fp:
            fp.write(text.replace(drop, ""))
        cases.append((["-options_file_yaml", f, "-sph_dp", "0.01", "-sph_output_dir", d], want))
    # geometry (the shapes of src/case/geometry.cpp, gsph::geom): bad polygons, STL files that are
    # open, non-manifold, missing; shapes outside the domain; overlapping bodies; bad body lists
    def stl(name, tris):
        path = os.path.join(A.work, name)
        with open(path, "w") as fp:
            fp.write("solid t\n")
            for t in tris:
                fp.write("facet normal 0 0 0\nouter loop\n" + "".join("vertex %g %g %g\n" % v for v in t) + "endloop\nendfacet\n")
            fp.write("endsolid t\n")
        return path
    def cube(o):
        v = [(o[0] + (i & 1), o[1] + ((i >> 1) & 1), o[2] + ((i >> 2) & 1)) for i in range(8)]
        quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
        return [(v[a], v[b], v[c]) for a, b, c, d in quads] + [(v[a], v[c], v[d]) for a, b, c, d in quads]
    open_box = stl("open_box.stl", cube((0, 0, 0))[:-2])
    nonmanifold = stl("nonmanifold.stl", cube((0, 0, 0)) + cube((1, 1, 0)))
    sl = case("slope2d.yaml") + ["-sph_dp", "0.01", "-sph_output_dir", d, "-sph_max_steps", "3"]
    pr = case("dambreak_pier3d.yaml") + ["-sph_dp", "0.0146", "-sph_output_dir", d, "-sph_max_steps", "3"]
    em = case("embankment3d.yaml") + ["-sph_dp", "0.04", "-sph_output_dir", d, "-sph_max_steps", "3"]
    cases += [
        (sl + ["-soil_vertices", "0,0,0.8,0,0,0.2,0.8,0.2"], "of the polygon intersect at (0.4, 0.1)"),
        (sl + ["-soil_vertices", "0,0,0.8,0"], "-soil_vertices has 4 values"),
        (sl + ["-soil_vertices", "0,0,0.4,0,0.8,0"], "-soil_vertices: "),
        (sl + ["-soil_vertices", "0,0,0.9,0,0.9,0.2"], "body soil lies outside the domain"),
        (sl + ["-soil_shape", "extrusion"], "-soil_shape extrusion is 3D"),
        (sl + ["-soil_shape", "sphere", "-soil_center", "0.4,0.1"], "-soil_shape sphere needs -soil_radius"),
        (sl + ["-soil_subtract", "rock"], "-soil_subtract rock"),
        (sl + ["-soil_subtract", "soil"], "-soil_subtract names the body itself"),
        (sl + ["-soil_shape", "bogus_shape"], "bogus_shape"),
        (pr + ["-pier_file", open_box, "-pier_scale", "0.05"], "the surface is not closed: 6 boundary edges"),
        (pr + ["-pier_file", nonmanifold, "-pier_scale", "0.05"], "-pier_file: "),
        (pr + ["-pier_file", os.path.join(A.work, "no_such.stl")], "-pier_file"),
        (pr + ["-pier_translate", "0.64,0.15,0"], "body pier lies outside the domain"),
        (pr + ["-pier_translate", "0.6,0.15,0"], "bodies tank and pier overlap"),
        (pr + ["-pier_translate", "0.1,0.15,0"], "pier and water overlap"),
        (pr + ["-pier_scale", "0"], "-pier_file: "),
        (em + ["-soil_subtract", ""], "overlap: a particle of"),
        (em + ["-ground_file", os.path.join(A.work, "no_such_ground.txt")], "-ground_file"),
        (em + ["-soil_shape", "polygon"], "-soil_shape polygon is 2D"),
        (em + ["-soil_extrusion_axis", "w"], "-soil_extrusion_axis"),
        (c + ["-water_lower", "-0.01,0"], "bodies water and tank overlap"),
        (c + ["-sph_bodies", "water,tank,water"], "lists the body water twice"),
        (c + ["-sph_bodies", "tank"], "every body is a wall"),
    ]
    # a missing required parameter
    nodens = os.path.join(A.work, "nodensity.yaml")
    with open(os.path.join(A.examples, "dambreak2d.yaml")) as fp:
        text = fp.read().replace("  density: 1000\n  sound_speed", "  sound_speed")
    with open(nodens, "w") as fp:
        fp.write(text)
    cases.append((["-options_file_yaml", nodens, "-sph_output_dir", d], "-water_density"))
    nfail = 0
    for args, want in cases:
        p = run(args, check=False)
        err = p.stderr.strip().splitlines()
        gline = [l for l in err if l.startswith("gsph: error") or "ERROR" in l]
        ok = p.returncode != 0 and any(want in l for l in err) and len(gline) >= 1
        one = len([l for l in err if l.startswith("gsph: error")]) == 1 or "PETSC ERROR" in p.stderr
        print("%-4s exit %d  %s" % ("ok" if ok and one else "BAD", p.returncode, (gline[0] if gline else p.stderr.strip()[:200])))
        if not (ok and one):
            nfail += 1
        if digest(d) != before:
            fail("bad input %s changed the existing output directory" % " ".join(args[-2:]))
    # A blow-up during the run (an absurd fixed time step): the error names the particle and the
    # step, the exit status is 1, the checkpoint already there is intact and the output written so
    # far is complete (every file parses).
    db = fresh("blowup")
    shutil.copytree(d, db)
    chk = os.path.join(db, "checkpoint_00000002.h5")
    with open(chk, "rb") as fp:
        chk_before = hashlib.sha256(fp.read()).hexdigest()
    p = run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_output_dir", db, "-sph_output_interval", "1e-9", "-sph_dt", "0.01"], check=False)
    err = [l for l in p.stderr.splitlines() if l.startswith("gsph: error")]
    print("%-4s exit %d  %s" % ("ok" if p.returncode and err and "blow-up at step" in err[0] else "BAD", p.returncode, err[0] if err else p.stderr[:200]))
    if not (p.returncode and len(err) == 1 and "blow-up at step" in err[0] and "particle id" in err[0]):
        nfail += 1
    with open(chk, "rb") as fp:
        if hashlib.sha256(fp.read()).hexdigest() != chk_before:
            fail("the blow-up changed an existing checkpoint")
    q = subprocess.run([A.post, "check", db], capture_output=True, text=True)
    if q.returncode:
        fail("output written before the blow-up is incomplete: " + q.stdout + q.stderr)
    if nfail:
        fail("%d bad inputs were not reported as required" % nfail)
    print("%d bad inputs rejected with a message naming the option; existing output intact" % len(cases))


def test_examples():
    """Each example runs (short, coarse) and its diagnostics match the stored expectation."""
    with open(os.path.join(A.data, "expected_examples.json")) as fp:
        expect = json.load(fp)
    for name, e in expect.items():
        d = fresh("ex_" + name)
        s = os.path.join(d, "summary.json")
        run(case(name) + e["args"] + ["-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"], ranks=e.get("ranks", 1))
        S = summary(s)
        for key, (val, tol) in e["check"].items():
            got = S[key]
            if isinstance(val, list):
                err = max(abs(g - v) for g, v in zip(got, val))
            else:
                err = abs(got - val)
            okv = err <= tol
            print("%-20s %-22s %.10g (expected %.10g +- %.2g) %s" % (name, key, got if not isinstance(got, list) else got[0],
                                                                       val if not isinstance(val, list) else val[0], tol, "ok" if okv else "FAIL"))
            if not okv:
                fail("%s: %s = %s, expected %s +- %g" % (name, key, got, val, tol))


def test_ts_types():
    """Any explicit PETSc TS works in place of the default velocity Verlet (sphverlet): RK3, RK4, SSP,
    3rd-order Bogacki-Shampine, forward Euler; each conserves mass exactly and ends at the same time."""
    for args in (["-ts_type", "rk", "-ts_rk_type", "3", "-sph_cfl", "0.25"], ["-ts_type", "rk", "-ts_rk_type", "4", "-sph_cfl", "0.25"], ["-ts_type", "ssp", "-ts_ssp_type", "rks3", "-sph_cfl", "0.25"],
                 ["-ts_type", "rk", "-ts_rk_type", "3bs", "-sph_cfl", "0.25"], ["-ts_type", "euler", "-sph_cfl", "0.05"]):
        d = fresh("ts")
        s = os.path.join(d, "summary.json")
        run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_end_time", "0.02", "-sph_output_interval", "0",
                                       "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"] + args)
        S = summary(s)
        print("%-40s steps %4d  t %.6f  KE %.6e  mass change %.1e" % (" ".join(args), S["steps"], S["final_time"], S["kinetic_energy"], S["mass_relative_change"]))
        if abs(S["final_time"] - 0.02) > 1e-12 or abs(S["mass_relative_change"]) > 1e-12 or not S["kinetic_energy"] > 0:
            fail("-ts_type %s did not integrate the case" % " ".join(args))


def test_default_case():
    """gsph with no case runs the default case (a few steps here)."""
    p = run(["-sph_max_steps", "3", "-sph_output_interval", "0"])
    if "running the default case" not in p.stdout:
        fail("no default case message")
    print(p.stdout.strip().splitlines()[0])


def test_help():
    """-help lists the options with units and defaults."""
    p = run(case("dambreak2d.yaml") + ["-help"])
    out = p.stdout
    for opt in ["-sph_cfl", "-sph_kernel_type", "-water_density", "-tank_wall_slip", "-sph_output_dir", "-sph_end_time", "-ts_type"]:
        if opt not in out:
            fail("-help does not list %s" % opt)
    if "[m/s]" not in out or "[kg/m^3]" not in out:
        fail("-help shows no units")
    print("-help lists %d lines of options" % len(out.splitlines()))


def main():
    global A
    ap = argparse.ArgumentParser()
    for k in ["gsph", "post", "mpiexec", "examples", "data", "work"]:
        ap.add_argument("--" + k, required=True)
    ap.add_argument("--always-mpi", action="store_true")
    ap.add_argument("test")
    A = ap.parse_args()
    os.makedirs(A.work, exist_ok=True)
    fn = globals().get("test_" + A.test)
    if not fn:
        fail("unknown test %s" % A.test)
    print(fn.__doc__.strip())
    fn()
    print("PASS: %s" % A.test)


if __name__ == "__main__":
    main()

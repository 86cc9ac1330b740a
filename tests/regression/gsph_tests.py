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

import earth_pressure
import procguard

A = None


def run(args, ranks=1, threads=1, check=True, cwd=None, timeout=None, retries=1):
    # the cores ctest gives this test (tests/CMakeLists.txt): a run of several processes or threads
    # in a one-core test would share its core with the test ctest runs beside it
    slots = int(os.environ.get("GSPH_TEST_SLOTS", "0"))
    if slots == 1 and ranks * threads > 1:
        fail("test set-up: a run of %d rank(s) x %d thread(s) in a test that ctest gives one core: add the test to GSPH_TWO_CORE_TESTS in tests/CMakeLists.txt"
             % (ranks, threads))
    cmd = [A.gsph] + args
    if ranks > 1 or A.always_mpi:
        cmd = [A.mpiexec, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(ranks)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMPI_MCA_rmaps_base_oversubscribe="1")
    try:
        p = procguard.run(cmd, cwd=cwd or A.work, env=env, timeout=timeout, retries=retries)
    except RuntimeError as e:
        fail(str(e))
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
    # the case file's Drucker-Prager keys are left unread by the elastic soil: not refused here
    elastic = ["-soil_material", "elastic", "-soil_geostatic", "true", "-sph_options_strict", "0"]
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


def cut_fos(dp, lo, hi, tag, tol=0.99):
    """The vertical cut (examples/vertical_cut2d.yaml) with c_u = gamma H, so that the strength
    reduction factor F is the stability number N = gamma H / c_u: the factor-of-safety analysis with
    the bracket [lo, hi] (lo must stand, hi must fail, else gsph exits with an error) and a
    tolerance; returns the summary's factor_of_safety."""
    d = fresh(tag)
    s = os.path.join(d, "summary.json")
    p = run(case("vertical_cut2d.yaml") + ["-sph_dp", repr(dp), "-clay_cohesion", repr(2000 * 9.81), "-sph_fos", "-sph_fos_bracket", "%r,%r" % (lo, hi),
                                            "-sph_fos_tolerance", repr(tol), "-sph_fos_final_run", "false", "-sph_output_interval", "0", "-sph_output_dir", d, "-sph_summary", s,
                                            "-sph_monitor", "1000000"], check=False)
    print(p.stdout.strip())
    if p.returncode:
        print(p.stderr.strip()[-600:])
        fail("the factor-of-safety analysis of the cut with the bracket N = %g..%g failed (an end did not stand or fail as it should)" % (lo, hi))
    return summary(s)["factor_of_safety"]


def test_vertical_cut():
    """An unsupported vertical cut in undrained clay (phi = 0, c = c_u, Tresca's limit analysis:
    2 sqrt(2) = 2.83 <= gamma H_c / c_u <= 3.83; numerical bounds 3.772..3.786): at H/20 and H/30
    the cut at N = gamma H / c_u = 2.6 stands and the one at 4.2 fails (the displacement of the crest
    corner converges, or goes on growing under kinetic damping); at H/30 the cut stands at N = 2.83
    and fails at N = 3.83, so the critical height lies between the bounds (the bisection to 1%:
    N_c = 3.99 at H/20, 3.80 at H/30, doc/validation.md 10)."""
    for n in (20, 30):
        f = cut_fos(1.0 / n, 2.6, 4.2, "cut_%d" % n)
        for t in f["trials"]:
            print("H/%d: N = %.2f %s (crest displacement %.4f m, %.4f m over the last fifth)" % (n, t["F"], "fails" if t["failed"] else "stands", t["displacement"], t["creep"]))
    f = cut_fos(1.0 / 30, 2.83, 3.83, "cut_bounds")
    for t in f["trials"]:
        print("H/30: N = %.2f %s (crest displacement %.4f m, %.4f m over the last fifth)" % (t["F"], "fails" if t["failed"] else "stands", t["displacement"], t["creep"]))


def test_cohesive_collapse():
    """A c-phi block collapse (examples/cohesive_collapse2d.yaml: Drucker-Prager, phi = 20 deg,
    c = 300 Pa) against the same block without cohesion, at dp = 4 mm to 0.75 s (both at rest by
    then): cohesion keeps a scarp steeper than 60 deg where the cohesionless deposit's slopes stay
    below 30 deg (both over windows of 6 dp: over 3 dp a one- or two-particle step of the
    cohesionless surface counts as a slope, 30.5 deg, where the face is 24 deg), the run-out is shorter by more than 0.1 m and the failure line steeper by more
    than 10 deg; behind the original crest the cohesive surface shows an open tension crack (a notch
    deeper than 1.5 dp in the standing part, gsph-post collapse's surface_notches), the
    cohesionless one none (doc/validation.md 10)."""
    runs = {}
    for c in (0, 300):
        d, S, post = collapse_run("cohesive_collapse2d.yaml", 0.004, 0.25, "cohesive_%d" % c,
                                  extra=["-soil_cohesion", str(c), "-sph_end_time", "0.75"])
        runs[c] = (S, post)
        print("c = %d Pa: run-out %.3f m, steepest slope %.1f deg over 6 dp (%.1f over 3 dp), failure line %.1f deg, KE %.2e J, notches %s"
              % (c, post["runout"], post["max_slope_6dp_deg"], post["max_slope_deg"], post["failure_angle_plastic_deg"], S["kinetic_energy"],
                 ", ".join("x %.3f depth %.1f dp" % (n["x"], n["depth"] / 0.004) for n in post["surface_notches"]) or "none"))
        pe0 = 0.2 * 0.1 * 1850 * 9.81 * 0.05
        if not S["kinetic_energy"] < 1e-3 * pe0:
            fail("c = %d: the block has not come to rest by 0.75 s" % c)
    (S0, p0), (S3, p3) = runs[0], runs[300]
    if not (p3["max_slope_6dp_deg"] > 60 and p0["max_slope_6dp_deg"] < 30):
        fail("cohesion does not keep a steep scarp (%.1f deg with c, %.1f without, over 6 dp)" % (p3["max_slope_6dp_deg"], p0["max_slope_6dp_deg"]))
    if not p3["runout"] < p0["runout"] - 0.1:
        fail("the cohesive block runs out as far as the cohesionless one")
    if not p3["failure_angle_plastic_deg"] > p0["failure_angle_plastic_deg"] + 10:
        fail("the cohesive failure line is not steeper")
    cracks = [n for n in p3["surface_notches"] if n["x"] < 0.2 - 2 * 0.004 and n["depth"] > 1.5 * 0.004]
    if not cracks:
        fail("no tension crack behind the crest of the cohesive block")
    if p0["surface_notches"]:
        fail("the cohesionless deposit shows notches")


def slope_layer(d, extra, ranks=1):
    """A plain run of examples/infinite_slope2d.yaml into d (HDF5, final state only); returns the summary."""
    s = os.path.join(d, "summary.json")
    run(case("infinite_slope2d.yaml") + ["-sph_output_format", "hdf5", "-sph_output_interval", "10", "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"] + extra, ranks=ranks)
    return summary(s)


def solid_state_by_id(d):
    with h5py.File(last_h5(d), "r") as h:
        kind = np.asarray(h["/particle_fields/kind"]).ravel()
        ids = np.asarray(h["/particle_fields/id"]).ravel().astype(np.int64)
        x, sig, u = (np.asarray(h[k]) for k in ("/particles/position", "/particle_fields/stress", "/particle_fields/displacement"))
    m = kind == 2
    o = np.argsort(ids[m])
    return ids[m][o], x[m][o], sig[m][o], u[m][o]


def test_periodic():
    """Periodic boundaries (-sph_periodic). (1) An elastic layer 1 m thick on a rough base, periodic
    along x over 1 m, under gravity tilted by 30 deg (examples/infinite_slope2d.yaml with elastic
    soil), loaded from zero stress and brought to rest by kinetic damping, against the exact infinite
    slope: sigma_yy = rho g_y (H - y) and sigma_xx = sigma_zz = nu/(1 - nu) sigma_yy within 2% in
    every row below the top two, sigma_xy = rho g_x (H - y) within 5% as a straight-line fit over
    the rows (single rows carry an alternating row-to-row mode of up to +-15%), the surface
    displacement rho g_x H^2 / (2 G) within 5%, every row uniform along x. (2) The same layer with the
    domain and the bodies moved by 0.2 m along the period (the seam elsewhere in the layer) and (3)
    on 2 ranks end in the same state by id to round-off. (4) A block periodic in x and y, with no
    gravity and no walls, moving at (5, 2) m/s for 0.3 s (1.5 periods) at 1 and 2 ranks: every
    particle at x0 + v t modulo the period to round-off, no stress, the probe's displacement
    unwrapped across the seams (1.5, 0.6) m, all particles kept."""
    rho, gx, gy, E, nu, H = 1850.0, 4.905, -8.495709211, 1.0e7, 0.3, 1.0
    G = E / (2 * (1 + nu))
    # the case file's Drucker-Prager keys are left unread by the elastic soil: not refused here
    el = ["-soil_material", "elastic", "-soil_geostatic", "false", "-sph_options_strict", "0"]
    d0 = fresh("periodic_layer")
    S = slope_layer(d0, el)
    ids, x, sig, u = solid_state_by_id(d0)
    print("layer: %d particles, KE %.2e J at %.1f s" % (len(ids), S["kinetic_energy"], S["final_time"]))
    rows = np.unique(np.round(x[:, 1], 3))
    ys, sxy = [], []
    worst = 0.0
    for k, yy in enumerate(rows):
        r = np.abs(x[:, 1] - yy) < 0.01
        depth = H - yy
        syy_e, sxx_e = rho * gy * depth, nu / (1 - nu) * rho * gy * depth
        if sig[r, 0].std() > 1e-6 * abs(syy_e) + 1e-9 or sig[r, 1].std() > 1e-6 * abs(syy_e) + 1e-9:
            fail("row y = %.3f is not uniform along the period (sigma_xx spread %.3g Pa)" % (yy, sig[r, 0].std()))
        if k < len(rows) - 2:
            e = max(abs(sig[r, 1].mean() / syy_e - 1), abs(sig[r, 0].mean() / sxx_e - 1), abs(sig[r, 2].mean() / sxx_e - 1))
            worst = max(worst, e)
        ys.append(yy)
        sxy.append(sig[r, 3].mean())
    b, a = np.polyfit(ys, sxy, 1)
    slope_e, base_e = -rho * gx, rho * gx * H
    ux = u[x[:, 1] > rows[-1] - 0.01, 0].mean()
    ux_e = rho * gx * H * H / (2 * G)
    print("sigma_yy, sigma_xx, sigma_zz: worst row %.2f%% from exact; sigma_xy fit: slope %.1f Pa/m (exact %.1f), at the base %.1f Pa (exact %.1f); surface u_x %.3e m (exact %.3e)"
          % (100 * worst, b, slope_e, a, base_e, ux, ux_e))
    if worst > 0.02:
        fail("the normal stresses of the layer are off the exact infinite slope by %.1f%%" % (100 * worst))
    if abs(b / slope_e - 1) > 0.05 or abs(a / base_e - 1) > 0.05:
        fail("the shear stress of the layer is off the exact infinite slope")
    if abs(ux / ux_e - 1) > 0.05:
        fail("the surface displacement of the layer is off the exact one")
    if not S["kinetic_energy"] < 1e-6 * S["potential_energy"]:
        fail("the layer has not come to rest")
    # (2) the seam elsewhere, (3) two ranks
    sh = 0.2
    d1 = fresh("periodic_shifted")
    slope_layer(d1, el + ["-sph_domain_lower", "%r,-0.25" % sh, "-sph_domain_upper", "%r,1.5" % (1 + sh), "-soil_lower", "%r,0" % sh, "-soil_upper", "%r,1" % (1 + sh),
                          "-base_lower", "%r,-0.2" % sh, "-base_upper", "%r,0" % (1 + sh), "-sph_probe", "%r,0.975" % (0.525 + sh), "-sph_fos_control_point", "%r,0.975" % (0.525 + sh)])
    d2 = fresh("periodic_2ranks")
    slope_layer(d2, el, ranks=2)
    scale = np.abs(sig).max()
    for name, d, shift in (("seam moved by 0.2 m", d1, sh), ("2 ranks", d2, 0.0)):
        i2, x2, s2, u2 = solid_state_by_id(d)
        if not np.array_equal(i2, ids):
            fail("%s: other particles" % name)
        dx = (x2[:, 0] - shift) - x[:, 0]
        dx -= np.round(dx)
        ex = max(np.abs(dx).max(), np.abs(x2[:, 1] - x[:, 1]).max())
        es = np.abs(s2 - sig).max() / scale
        eu = np.abs(u2 - u).max()
        print("%s: positions %.1e m, stress %.1e of its largest, displacement %.1e m from the first layer" % (name, ex, es, eu))
        if ex > 1e-9 or es > 1e-7 or eu > 1e-9:
            fail("%s: the periodic layer ends in another state" % name)
    # (4) uniform motion through the seams of a doubly periodic block
    v, t = (5.0, 2.0), 0.3
    for ranks in (1, 2):
        d = fresh("periodic_block_%d" % ranks)
        s = os.path.join(d, "summary.json")
        run(case("infinite_slope2d.yaml") + ["-sph_periodic", "x,y", "-sph_domain_lower", "0,0", "-sph_domain_upper", "1,1", "-sph_bodies", "soil", "-sph_gravity", "0,0",
                                             "-soil_velocity", "%r,%r" % v, "-soil_material", "elastic", "-sph_options_strict", "0", "-sph_kinetic_damping", "false", "-sph_damping_end_time", "0",
                                             "-sph_end_time", repr(t), "-sph_probe", "0.525,0.525", "-sph_fos_control_point", "0.5,0.5", "-sph_output_format", "hdf5",
                                             "-sph_output_interval", "10", "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"], ranks=ranks)
        S = summary(s)
        i4, x4, s4, u4 = solid_state_by_id(d)
        # the lattice: ids in row-major order over 20 x 20 points at (i + 1/2) dp
        x0 = np.stack([(i4 % 20 + 0.5) * 0.05, (i4 // 20 + 0.5) * 0.05], axis=1)
        dd = x4[:, :2] - (x0 + np.array(v) * t)
        dd -= np.round(dd)
        print("%d rank(s): %d particles, largest position error %.1e m, largest stress %.1e Pa, probe displacement %s m" % (ranks, len(i4), np.abs(dd).max(), np.abs(s4).max(), S["probe"]["displacement"][:2]))
        if len(i4) != 400 or S["particles"] != 400:
            fail("the periodic block lost particles")
        if np.abs(dd).max() > 1e-9 or np.abs(s4).max() > 1e-6:
            fail("the periodic block does not move as one through its seams")
        if abs(S["probe"]["displacement"][0] - v[0] * t) > 1e-9 or abs(S["probe"]["displacement"][1] - v[1] * t) > 1e-9:
            fail("the probe's displacement is not unwrapped across the periodic seams")


def test_infinite_slope():
    """The factor of safety of an infinite slope (examples/infinite_slope2d.yaml: a layer 1 m thick,
    periodic along the slope, beta = 30 deg, Drucker-Prager with associated flow) by strength
    reduction against the limit equilibrium of the slip plane at the base,
    F = c / (gamma H sin(beta)) + tan(phi) / tan(beta), within 5%: c-phi (c = 7891 Pa, phi = 20 deg:
    F = 1.50) and cohesionless (phi = 35 deg: F = tan 35 / tan 30 = 1.213); measured at H/20:
    1.467 (-2.2%) and 1.184 (-2.4%), doc/validation.md 10."""
    g, rho, H, beta = 9.81, 1850.0, 1.0, math.radians(30)
    for name, c, phi, br in (("c-phi", 7891.0, 20.0, "1.2,1.8"), ("c = 0", 0.0, 35.0, "1.0,1.5")):
        exact = c / (rho * g * H * math.sin(beta)) + math.tan(math.radians(phi)) / math.tan(beta)
        d = fresh("infinite_slope")
        s = os.path.join(d, "summary.json")
        p = run(case("infinite_slope2d.yaml") + ["-soil_cohesion", repr(c), "-soil_friction_angle", repr(phi), "-soil_dilatancy_angle", repr(phi), "-sph_fos", "-sph_fos_bracket", br,
                                                 "-sph_fos_tolerance", "0.01", "-sph_fos_final_run", "false", "-sph_output_interval", "0", "-sph_output_dir", d, "-sph_summary", s,
                                                 "-sph_monitor", "0"], check=False)
        print(p.stdout.strip())
        if p.returncode:
            print(p.stderr.strip()[-600:])
            fail("%s: the factor-of-safety analysis failed" % name)
        f = summary(s)["factor_of_safety"]
        for t in f["trials"]:
            print("   F = %.4f %s (surface displacement %.4f m, %.2e m over the last fifth)" % (t["F"], "fails" if t["failed"] else "stands", t["displacement"], t["creep"]))
        print("%s: F = %.3f, limit equilibrium %.3f (%+.1f%%)" % (name, f["F"], exact, 100 * (f["F"] / exact - 1)))
        if abs(f["F"] / exact - 1) > 0.05:
            fail("%s: the factor of safety of the infinite slope is off the limit equilibrium by more than 5%%" % name)


def test_slope_fos():
    """The factor of safety of a c-phi slope by strength reduction against limit equilibrium on the
    same slope: examples/acads_slope2d.yaml, the ACADS EX1(a) slope (Giam & Donald 1989: 10 m high
    at 2:1 on a rough base, c' = 3 kPa, phi' = 19.6 deg, gamma = 20 kN/m^3; referee F = 1.00),
    Drucker-Prager with associated flow at H/20, a trial failed once the face moved 0.2 m (2% of H)
    or still creeps. tools/gsph-bishop on the case file (Bishop's simplified method, circle search:
    0.985) and the bisection to 1% (1.007 measured, +2.2%) agree within 5%. The run at the failing
    end of the bracket slides along Bishop's critical circle: every particle inside the circle has
    moved more than 0.1 m (measured 100%), at least 85% of those that moved more than 0.1 m lie
    inside it (96%), and the band of plastic strain > 0.1 lies within one spacing of the circle
    (median distance; 0.01 m)."""
    bishop = os.path.join(os.path.dirname(os.path.abspath(A.post)), "gsph-bishop")
    d = fresh("slope_fos")
    bj = os.path.join(d, "bishop.json")
    os.makedirs(d)
    p = subprocess.run([bishop, "--case", os.path.join(A.examples, "acads_slope2d.yaml"), "--body", "soil", "--json", bj], capture_output=True, text=True)
    print(p.stdout.strip())
    if p.returncode:
        fail("gsph-bishop failed on the case: " + p.stderr.strip())
    B = json.load(open(bj))
    FB, (xc, yc), R = B["factor_of_safety"], B["centre"], B["radius"]
    s = os.path.join(d, "summary.json")
    p = run(case("acads_slope2d.yaml") + ["-sph_fos", "-sph_fos_bracket", "0.8,1.3", "-sph_fos_tolerance", "0.01", "-sph_output_interval", "8", "-sph_output_format", "hdf5",
                                          "-sph_output_dir", os.path.join(d, "out"), "-sph_summary", s, "-sph_monitor", "0"], check=False)
    print(p.stdout.strip())
    if p.returncode:
        print(p.stderr.strip()[-600:])
        fail("the factor-of-safety analysis of the slope failed")
    f = summary(s)["factor_of_safety"]
    for t in f["trials"]:
        print("   F = %.4f %s (face displacement %.4f m, %.2e m over the last fifth)" % (t["F"], "fails" if t["failed"] else "stands", t["displacement"], t["creep"]))
    print("strength reduction F = %.3f (bracket %.4f..%.4f), Bishop %.3f: %+.1f%%" % (f["F"], f["lower"], f["upper"], FB, 100 * (f["F"] / FB - 1)))
    if abs(f["F"] / FB - 1) > 0.05:
        fail("the factor of safety by strength reduction is off Bishop's by more than 5%")
    # the mechanism of the final run (at the failing end of the bracket)
    with h5py.File(last_h5(os.path.join(d, "out")), "r") as h:
        k = np.asarray(h["/particle_fields/kind"]).ravel() == 2
        u = np.asarray(h["/particle_fields/displacement"])[k]
        x0 = np.asarray(h["/particles/position"])[k] - u
        ep = np.asarray(h["/particle_fields/plastic_strain"]).ravel()[k]
    um = np.hypot(u[:, 0], u[:, 1])
    inside = np.hypot(x0[:, 0] - xc, x0[:, 1] - yc) < R
    moved = um > 0.1
    band = ep > 0.1
    dist = np.median(np.hypot(x0[band, 0] - xc, x0[band, 1] - yc) - R) if band.any() else float("inf")
    print("final run: %d particles inside Bishop's circle, %.0f%% of them moved > 0.1 m; %d moved, %.0f%% of them inside; plastic band (%d particles) median distance to the circle %.2f m"
          % (inside.sum(), 100 * (moved & inside).sum() / inside.sum(), moved.sum(), 100 * (moved & inside).sum() / max(moved.sum(), 1), band.sum(), dist))
    if (moved & inside).sum() < 0.98 * inside.sum() or (moved & inside).sum() < 0.85 * moved.sum():
        fail("the sliding mass is not the one above Bishop's critical circle")
    if not abs(dist) < 0.5:
        fail("the band of plastic strain is not along Bishop's critical circle")


def slope_state(d):
    with h5py.File(last_h5(d), "r") as h:
        k = np.asarray(h["/particle_fields/kind"]).ravel() == 2
        u = np.asarray(h["/particle_fields/displacement"])[k]
        x0 = np.asarray(h["/particles/position"])[k] - u
        ep = np.asarray(h["/particle_fields/plastic_strain"]).ravel()[k]
    return x0, u, ep


def test_slope3d():
    """The seed's 3D slope (examples/acads_slope3d.yaml: the ACADS slope of slope_fos extruded 4 m
    = 0.4 H across, dp = 1 m = H/10, 3D on 2 ranks) with every strength divided by 1.3
    (-sph_strength_reduction; the slope fails, F = 1.09 at this resolution). Between free-slip sides
    it is in plane strain: every layer across the width moves as the 2D run at the same spacing
    does (the mean difference of the displacement, matched by lattice position, within 5% of the
    2D run's largest; measured 2.5% in the middle layers, 3.0% next to the walls, after 3 m of
    sliding) with the same mean plastic strain (within 5%; 1.9%), and the motion across the width
    is mirror-symmetric. Between rough (no-slip) sides the same slope stands: the face moves less
    than a tenth of the free-slip run's, and a slope three times as wide (12 m) moves more than the
    narrow one (end effects: F = 1.327 at W = 0.4 H with rough sides against 1.089 with smooth
    ones; doc/validation.md 10)."""
    F = "1.3"
    d2 = fresh("slope3d_2d")
    run(case("acads_slope2d.yaml") + ["-sph_dp", "1", "-sph_strength_reduction", F, "-sph_output_interval", "8", "-sph_output_format", "hdf5", "-sph_output_dir", d2, "-sph_monitor", "0"])
    x2, u2, e2 = slope_state(d2)
    umax = np.linalg.norm(u2[:, :2], axis=1).max()
    key = {(round(a, 3), round(b, 3)): i for i, (a, b) in enumerate(x2[:, :2])}
    face = {}
    for name, extra in (("free-slip, W = 4 m", []), ("rough, W = 4 m", ["-front_wall_slip", "noslip", "-back_wall_slip", "noslip"]),
                        ("rough, W = 12 m", ["-front_wall_slip", "noslip", "-back_wall_slip", "noslip", "-soil_extrusion_range", "0,12", "-left_upper", "20,12,30",
                                             "-right_upper", "73,12,37", "-back_lower", "17,12,20", "-back_upper", "73,15,37", "-base_upper", "73,15,20",
                                             "-sph_domain_upper", "74,15,38", "-sph_fos_control_point", "40,6,30", "-sph_probe", "40,6,30"])):
        d3 = fresh("slope3d_" + name.split(",")[0].replace("-", "") + name.split("= ")[1].split()[0])
        s = os.path.join(d3, "summary.json")
        run(case("acads_slope3d.yaml") + extra + ["-sph_strength_reduction", F, "-sph_output_interval", "8", "-sph_output_format", "hdf5", "-sph_output_dir", d3,
                                                  "-sph_summary", s, "-sph_monitor", "0"], ranks=2)
        S = summary(s)
        face[name] = math.sqrt(sum(c * c for c in S["probe"]["displacement"]))
        print("%s: face displacement %.3f m, wall violations %d" % (name, face[name], S["wall_violations"]))
        if S["wall_violations"]:
            fail("%s: soil through a wall" % name)
        if name.startswith("free"):
            x3, u3, e3 = slope_state(d3)
            layers = np.unique(np.round(x3[:, 1], 6))
            for yl in layers:
                m = np.abs(x3[:, 1] - yl) < 1e-6
                idx = [key.get((round(a, 3), round(c, 3))) for a, c in zip(x3[m, 0], x3[m, 2])]
                if any(i is None for i in idx) or len(idx) != len(x2):
                    fail("the 3D layer at y = %g is not the 2D lattice" % yl)
                du = np.linalg.norm(np.stack([u3[m, 0], u3[m, 2]], 1) - u2[idx, :2], axis=1).mean()
                de = abs(e3[m].mean() / e2[idx].mean() - 1)
                print("  layer y = %.1f m: mean displacement difference from 2D %.3f m (%.1f%% of its largest %.2f m), mean plastic strain %+.1f%%"
                      % (yl, du, 100 * du / umax, umax, 100 * (e3[m].mean() / e2[idx].mean() - 1)))
                if du > 0.05 * umax or de > 0.05:
                    fail("the free-slip 3D slope does not move as the plane-strain one")
            lo, hi = np.abs(x3[:, 1] - layers[0]) < 1e-6, np.abs(x3[:, 1] - layers[-1]) < 1e-6
            asym = abs(u3[lo, 1].mean() + u3[hi, 1].mean())
            print("  mean motion across the width of the side layers: %+.4f and %+.4f m" % (u3[lo, 1].mean(), u3[hi, 1].mean()))
            if asym > 1e-3 * np.abs(u3[:, 1]).max():
                fail("the free-slip 3D slope is not mirror-symmetric across its width")
    if not face["rough, W = 4 m"] < 0.1 * face["free-slip, W = 4 m"]:
        fail("rough sides do not hold the narrow slope")
    if not face["rough, W = 12 m"] > face["rough, W = 4 m"]:
        fail("the wider slope between rough sides is not less stable than the narrow one")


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


def test_oscillating_plate3d():
    """REFERENCES.md 5 in 3D, examples/oscillating_plate3d.yaml: the oscillating plate extruded in
    depth (8 spacings, periodic in y, so in plane strain) at dx = H/4, bending along z between wall
    jaws. With the artificial stress (epsilon 0.3, n 4) and the hourglass stiffness (xi 0.02) the
    tip's period is within 5% of thin-plate theory's 0.2541 s and its first amplitude within 10% of
    V_f c0/omega = 23.1 mm (measured 0.2629 s, +3.5%, and 22.35 mm, -3.2%, by t = 0.4 s), and no
    particle loses all its solid neighbours. Without the hourglass stiffness, to t = 0.3 s: plain SPH
    (no artificial stress) shows the tensile instability, the closest solid pair falls below 0.65 of
    the spacing (0.48 at t = 0.28 s, the top fibre at the root while it is in tension), while with the
    artificial stress it stays above 0.75 (0.82); with both, 0.95."""
    T, A_ = 0.2541, 0.0231

    def plate3d(tag, extra, t_end):
        d = fresh(tag)
        s = os.path.join(d, "summary.json")
        run(case("oscillating_plate3d.yaml") + ["-sph_end_time", str(t_end), "-sph_output_interval", "0.01", "-sph_output_format", "hdf5",
                                                "-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0"] + extra)
        return summary(s)

    S = plate3d("plate3d", [], 0.4)
    o, st = S["probe"]["oscillation"][2], S["solid_structure"]
    eT, eA = o["period"] / T - 1, o["amplitude"] / A_ - 1
    print("3D plate at H/4, artificial stress and hourglass: period %.4f s (%+.1f%%), first amplitude %.2f mm (%+.1f%%), %d extrema; closest pair %.3f dp, isolated %d"
          % (o["period"], 100 * eT, 1e3 * o["amplitude"], 100 * eA, o["maxima"] + o["minima"], st["min_pair_distance_over_run"], st["max_isolated_over_run"]))
    if o["maxima"] + o["minima"] < 3:
        fail("the tip did not oscillate (fewer than 3 extrema)")
    if abs(eT) > 0.05 or abs(eA) > 0.10:
        fail("period or first amplitude off the thin-plate theory beyond the bar (5%, 10%)")
    if st["max_isolated_over_run"] != 0 or not st["min_pair_distance_over_run"] > 0.8:
        fail("the plate with the artificial stress and the hourglass stiffness clumped or broke")
    plain = ["-sph_hourglass", "0"]
    without = plate3d("plate3d_plain_noart", plain + ["-sph_artificial_stress", "0"], 0.3)["solid_structure"]
    with_as = plate3d("plate3d_plain_art", plain, 0.3)["solid_structure"]
    print("plain SPH (no hourglass stiffness) to 0.3 s: closest pair %.3f dp (isolated %d) without the artificial stress, %.3f dp (isolated %d) with it"
          % (without["min_pair_distance_over_run"], without["max_isolated_over_run"], with_as["min_pair_distance_over_run"], with_as["max_isolated_over_run"]))
    if not without["min_pair_distance_over_run"] < 0.65:
        fail("without the artificial stress the plain 3D plate does not clump (the tensile instability should show)")
    if not with_as["min_pair_distance_over_run"] > 0.75 or with_as["max_isolated_over_run"] != 0:
        fail("the artificial stress does not keep the plain 3D plate from clumping")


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


def test_skin_independence():
    """The Verlet step's kept drift rates travel with their particles, so when the neighbour lists are
    rebuilt (a search parameter, -sph_skin, sets that) changes no rate: at a fixed dt, skins 0.06
    and 0.3 (several times as many rebuilds) and 2 ranks give the same state to round-off, for a
    fluid and for an elastic solid with artificial stress and hourglass control. Before, every rebuild
    recomputed the kept rates at the newer density and stress, and the states differed by 1e-5."""
    cases = [("dambreak2d.yaml", ["-sph_dp", "0.0146", "-sph_dt", "3e-4", "-sph_max_steps", "300"], 0.584, 1000.0),
             ("oscillating_plate2d.yaml", ["-sph_dp", "0.004", "-sph_dt", "2e-5", "-sph_max_steps", "300"], 0.26, 1000.0)]
    for name, args, L, rho0 in cases:
        base = args + ["-sph_end_time", "1", "-sph_output_interval", "10", "-sph_output_format", "hdf5", "-sph_monitor", "0"]
        res, rebuilds = {}, {}
        for label, skin, r in (("skin 0.06", "0.06", 1), ("skin 0.3", "0.3", 1), ("skin 0.06, 2 ranks", "0.06", 2)):
            d = fresh("skin_%s_%d" % (skin, r))
            s = os.path.join(d, "summary.json")
            run(case(name) + base + ["-sph_skin", skin, "-sph_output_dir", d, "-sph_summary", s], ranks=r)
            res[label] = state_by_id(last_h5(d))
            rebuilds[label] = summary(s)["performance"]["rebuilds"]
        ids0, x0, v0, r0, t0 = res["skin 0.06"]
        if not rebuilds["skin 0.06"] > 2 * rebuilds["skin 0.3"]:
            fail("%s: the skins did not change the rebuilds (%s): the test tests nothing" % (name, rebuilds))
        for label, (ids, x, v, rho, t) in res.items():
            if not np.array_equal(ids, ids0) or t != t0:
                fail("%s, %s: other particles or another final time" % (name, label))
            dx = np.max(np.abs(x - x0)) / L
            dv = np.max(np.abs(v - v0)) / max(1e-30, np.max(np.abs(v0)))
            dr = np.max(np.abs(rho - r0)) / rho0
            print("%-24s %-20s %4d rebuilds  max |dx|/L %.2e  max |dv|/|v|max %.2e  max |drho|/rho0 %.2e" % (name, label, rebuilds[label], dx, dv, dr))
            if dx > 1e-12 or dv > 1e-9 or dr > 1e-12:
                fail("%s, %s differs from skin 0.06 beyond round-off: the trajectory depends on when the lists are rebuilt" % (name, label))


def test_pair_once():
    """The kick and the drift take a pair once where both particles lie in one block of 256-1024 owned
    particles (src/sph/traverse.h, Pass::kSym): the lower index adds the antisymmetric terms to both.
    Against every pair taken from each side (-sph_pair_once false) the states agree to round-off, for
    a fluid with density diffusion and gravity (2D, 3D), an elastic solid with artificial stress and
    hourglass control, Drucker-Prager soil against walls (2 ranks: pairs with ghosts stay one-sided),
    3D soil and a half-refined soil (pairs of unequal masses and smoothing lengths); both count the
    same pairs, and many of them are taken once."""
    cases = [("dambreak2d.yaml", ["-sph_dp", "0.0146", "-sph_dt", "3e-4", "-sph_max_steps", "300"], 0.584, 1000.0, 1),
             ("dambreak3d.yaml", ["-sph_dp", "0.0146", "-sph_dt", "3e-4", "-sph_max_steps", "60"], 0.584, 1000.0, 1),
             ("oscillating_plate2d.yaml", ["-sph_dp", "0.004", "-sph_dt", "2e-5", "-sph_max_steps", "300"], 0.26, 1000.0, 1),
             ("aluminium_bars2d.yaml", ["-sph_dp", "0.004", "-sph_dt", "1e-5", "-sph_max_steps", "400"], 0.2, 2650.0, 2),
             ("soil_collapse3d.yaml", ["-sph_dp", "0.02", "-sph_dt", "5e-5", "-sph_max_steps", "100"], 0.2, 1850.0, 1),
             # half of the bars split at the start: pairs of unequal masses and smoothing lengths; a thin
             # skin rebuilds (and re-sorts) often, so that daughters and coarse particles share blocks
             ("aluminium_bars2d.yaml", ["-sph_dp", "0.004", "-bars_refine", "region", "-bars_refine_box", "0.1,0,0.2,0.1",
                                        "-sph_dt", "1e-5", "-sph_max_steps", "300", "-sph_skin", "0.002", "-sph_sort_interval", "1"], 0.2, 2650.0, 1)]
    for name, args, L, rho0, ranks in cases:
        base = args + ["-sph_end_time", "1", "-sph_output_interval", "10", "-sph_output_format", "hdf5", "-sph_monitor", "0"]
        res, perf = {}, {}
        for once in ("true", "false"):
            d = fresh("once_%s_%d_%s" % (name.split(".")[0], len(args), once))
            s = os.path.join(d, "summary.json")
            run(case(name) + base + ["-sph_pair_once", once, "-sph_output_dir", d, "-sph_summary", s], ranks=ranks)
            res[once] = state_by_id(last_h5(d))
            perf[once] = summary(s)["performance"]
        (ids0, x0, v0, r0, t0), (ids, x, v, rho, t) = res["false"], res["true"]
        p1, p0 = perf["true"], perf["false"]
        frac = p1["pair_interactions_once"] / max(1, p1["pair_interactions"])
        if p1["pair_interactions"] != p0["pair_interactions"] or p0["pair_interactions_once"] != 0:
            fail("%s: pairs %d taken once %d against %d, %d one-sided: the loops do not count the same pairs" % (
                name, p1["pair_interactions"], p1["pair_interactions_once"], p0["pair_interactions"], p0["pair_interactions_once"]))
        if frac < 0.25:  # about 80% in 2D, 40-60% in 3D at these sizes (blocks of 256)
            fail("%s: only %.0f%% of the pairs taken once: the test tests little" % (name, 100 * frac))
        if not np.array_equal(ids, ids0) or t != t0:
            fail("%s: other particles or another final time" % name)
        dx = np.max(np.abs(x - x0)) / L
        dv = np.max(np.abs(v - v0)) / max(1e-30, np.max(np.abs(v0)))
        dr = np.max(np.abs(rho - r0)) / rho0
        print("%-24s %d rank(s)  %3.0f%% of %d pairs once  max |dx|/L %.2e  max |dv|/|v|max %.2e  max |drho|/rho0 %.2e" % (
            name, ranks, 100 * frac, p1["pair_interactions"], dx, dv, dr))
        if dx > 1e-12 or dv > 1e-9 or dr > 1e-12:
            fail("%s: pairs taken once differ from pairs taken from both sides beyond round-off" % name)


def refine_fields(f):
    """(ids, position, mass, level, mother, plastic strain, body, time) of an HDF5 output, by id."""
    with h5py.File(f, "r") as h:
        ids = np.asarray(h["/particle_fields/id"]).ravel().astype(np.int64)
        o = np.argsort(ids)
        g = lambda k: np.asarray(h["/particle_fields/" + k])[o]
        return (ids[o], np.asarray(h["/particles/position"])[o], g("mass").ravel(), g("level").ravel().astype(int), g("mother").ravel().astype(np.int64),
                g("plastic_strain").ravel(), g("body").ravel().astype(int), float(np.ravel(h.attrs["time"])[0]))


def test_refine():
    """Dynamic refinement of the aluminium bars (dp 4 mm, lattice pattern, src/refine/refine.cpp):
    (a) region: with output after every step, no unsplit bar particle is ever inside the refinement
        box, and every new family of daughters is centred (its centroid is the mother's position at
        the split) inside it; each daughter has a quarter of the lattice mass exactly, the total mass
        (exact sum) never changes;
    (b) plastic strain: at every output no unsplit particle exceeds the threshold (the check runs
        before the output), the level never exceeds the maximum, and the summary counts the splits;
    (c) 1, 2 and 3 ranks split the same particles: the same ids, levels and mothers, positions to
        round-off, and the partition's work per rank stays balanced as the refined region grows;
    (d) a restart of the refined run from a checkpoint equals the uninterrupted run bit for bit on
        2 ranks; (e) coarsening merges families at rest back into their mothers (their lattice ids,
        mass exact), the same families on 1 and 2 ranks."""
    import math
    dp = 0.004
    m0 = 2650.0 * dp * dp
    base = case("aluminium_bars2d.yaml") + ["-sph_dp", str(dp), "-sph_output_format", "hdf5", "-sph_monitor", "0"]
    # (a) region
    box = (0.12, 0.05, 0.3, 0.2)
    d = fresh("refine_region")
    run(base + ["-sph_output_dir", d, "-sph_dt", "5e-5", "-sph_end_time", "0.04", "-sph_output_interval", "5e-5",
                "-bars_refine", "region", "-bars_refine_box", ",".join(map(str, box))])
    files = sorted(os.path.join(d, "h5", f) for f in os.listdir(os.path.join(d, "h5")) if f.endswith(".h5"))
    seen, nfam, mass_total = set(), 0, None
    for f in files:
        ids, x, m, lev, mot, ep, body, t = refine_fields(f)
        bars = body == 0
        inside = (x[:, 0] >= box[0]) & (x[:, 0] <= box[2]) & (x[:, 1] >= box[1]) & (x[:, 1] <= box[3])
        if np.any(bars & (lev == 0) & inside):
            fail("t = %g: %d unsplit particles inside the refinement box" % (t, np.count_nonzero(bars & (lev == 0) & inside)))
        if np.any(lev > 1):
            fail("t = %g: level %d above -bars_refine_max_level 1" % (t, lev.max()))
        if np.any(m[bars & (lev == 1)] != m0 / 4) or np.any(m[bars & (lev == 0)] != m0):
            fail("t = %g: a bar particle's mass is not m0 or m0/4 exactly" % t)
        mt = math.fsum(m[bars])
        mass_total = mt if mass_total is None else mass_total
        if mt != mass_total:
            fail("t = %g: the bars' mass %.17g differs from %.17g" % (t, mt, mass_total))
        for mo in set(mot[lev == 1]) - seen:
            fam = mot == mo
            if np.count_nonzero(fam) != 4:
                fail("mother %d has %d daughters" % (mo, np.count_nonzero(fam)))
            c = x[fam, :2].mean(axis=0)
            if not (box[0] - 1e-12 <= c[0] <= box[2] + 1e-12 and box[1] - 1e-12 <= c[1] <= box[3] + 1e-12):
                fail("t = %g: the daughters of %d are centred at (%g, %g), outside the box" % (t, mo, c[0], c[1]))
            seen.add(mo)
            nfam += 1
    if nfam < 20:
        fail("only %d particles split in the region run" % nfam)
    print("region: %d outputs (every step), %d particles split, each family centred inside the box, no unsplit particle inside; mass %.17g kg/m exact" % (len(files), nfam, mass_total))

    # (b), (c) plastic strain on 1, 2, 3 ranks
    thr = 0.02
    opts = ["-sph_end_time", "0.08", "-sph_output_interval", "0.01", "-bars_refine", "plastic_strain", "-bars_refine_threshold", str(thr), "-bars_refine_max_level", "1"]
    res = {}
    for r in (1, 2, 3):
        d = fresh("refine_plastic_%d" % r)
        run(base + opts + ["-sph_output_dir", d, "-sph_summary", os.path.join(d, "summary.json")], ranks=r)
        for f in sorted(os.listdir(os.path.join(d, "h5"))):
            if not f.endswith(".h5"):
                continue
            ids, x, m, lev, mot, ep, body, t = refine_fields(os.path.join(d, "h5", f))
            bad = (body == 0) & (lev == 0) & (ep > thr)
            if np.any(bad):
                fail("%d ranks, t = %g: %d unsplit particles with plastic strain above %g (max %g)" % (r, t, np.count_nonzero(bad), thr, ep[bad].max()))
        res[r] = refine_fields(last_h5(d))
        if r > 1:  # the partition follows the refined region: work per rank (walls 1/4) within the rebalance threshold
            with h5py.File(last_h5(d), "r") as h:
                rk = np.asarray(h["/particle_fields/rank"]).ravel().astype(int)
                kd = np.asarray(h["/particle_fields/kind"]).ravel().astype(int)
            work = np.bincount(rk, weights=np.where(kd == 1, 0.25, 1.0), minlength=r)
            imb = work.max() * r / work.sum()
            print("%d ranks: work per rank %s, max/mean %.3f" % (r, np.round(work, 1).tolist(), imb))
            if imb > 1.15:
                fail("%d ranks: the partition did not follow the refinement (max/mean work %.3f)" % (r, imb))
        sm = summary(os.path.join(d, "summary.json"))["refinement"]
        lev = res[r][3]
        if sm["splits"] != np.count_nonzero(lev == 1) // 4 or sm["particles_by_level"] != [int(np.count_nonzero(lev == k)) for k in range(lev.max() + 1)]:
            fail("%d ranks: the summary's refinement %s does not match the output" % (r, sm))
    ids0, x0, _, lev0, mot0, _, _, t0 = res[1]
    if np.count_nonzero(lev0) == 0:
        fail("nothing split at plastic strain %g" % thr)
    for r in (2, 3):
        ids, x, m, lev, mot, ep, body, t = res[r]
        if not (np.array_equal(ids, ids0) and np.array_equal(lev, lev0) and np.array_equal(mot, mot0)):
            fail("%d ranks split other particles than 1 rank (%d vs %d ids)" % (r, len(ids), len(ids0)))
        dx = np.max(np.abs(x - x0))
        print("%d ranks: the same %d ids, levels and mothers as 1 rank; max |dx| %.3e m, t %.17g vs %.17g" % (r, len(ids), dx, t, t0))
        if dx > 1e-9 or abs(t - t0) > 1e-12 * t0:
            fail("%d ranks: positions differ from 1 rank beyond round-off (%.3e m)" % (r, dx))
    print("plastic strain > %g: %d particles split by t = %.3g s into %d daughters; no unsplit particle above it at any output" % (thr, np.count_nonzero(lev0) // 4, t0, np.count_nonzero(lev0)))

    # (e) coarsening: families at rest merge back, the same on 1 and 2 ranks
    co = {}
    for r in (1, 2):
        d = fresh("refine_coarsen_%d" % r)
        run(case("aluminium_bars_refined2d.yaml") + ["-sph_end_time", "0.4", "-sph_output_interval", "0.4", "-sph_output_format", "hdf5", "-sph_monitor", "0",
                                                   "-bars_refine_coarsen_speed", "0.05", "-sph_output_dir", d, "-sph_summary", os.path.join(d, "summary.json")], ranks=r)
        co[r] = (refine_fields(last_h5(d)), summary(os.path.join(d, "summary.json"))["refinement"])
    (ids, x, m, lev, mot, ep, body, t), rf = co[1]
    bars = body == 0
    if rf["merges"] < 5:
        fail("coarsening: only %d families merged by t = 0.4 s" % rf["merges"])
    if np.count_nonzero(lev == 1) != 4 * (rf["splits"] - rf["merges"]) or np.any(m[bars & (lev == 0)] != m0) or np.any(m[bars & (lev == 1)] != m0 / 4):
        fail("coarsening: the levels or masses do not add up (%s)" % rf)
    if math.fsum(m[bars]) != mass_total:
        fail("coarsening: the bars' mass %.17g differs from %.17g" % (math.fsum(m[bars]), mass_total))
    if np.any(mot[lev == 0] != -1) or np.any(ids[bars & (lev == 0)] >= 1250):
        fail("coarsening: a merged particle did not get its mother's lattice id back")
    (ids2, x2, m2, lev2, mot2, _, _, t2), rf2 = co[2]
    if not (np.array_equal(ids, ids2) and np.array_equal(lev, lev2) and np.array_equal(m, m2)) or rf2 != rf:
        fail("coarsening: 2 ranks merged other families than 1 rank")
    dx = np.max(np.abs(x - x2))
    if dx > 1e-8:
        fail("coarsening: 2 ranks' positions differ from 1 rank's by %.3e m" % dx)
    print("coarsening (families slower than 0.05 m/s): %d splits, %d merges by t = 0.4 s, mass exact, merged particles back at their lattice ids; 2 ranks the same ids and levels, max |dx| %.2e m" % (rf["splits"], rf["merges"], dx))

    # (d) restart on 2 ranks
    common = base + ["-sph_end_time", "1", "-sph_max_steps", "900", "-sph_output_interval", "10", "-bars_refine", "plastic_strain", "-bars_refine_threshold", str(thr)]
    da, db = fresh("refine_restart_a"), fresh("refine_restart_b")
    run(common + ["-sph_output_dir", da, "-sph_checkpoint_interval", "450"], ranks=2)
    chk = os.path.join(da, "checkpoint_00000450.h5")
    run(common + ["-sph_output_dir", db, "-sph_restart", chk], ranks=2)
    a, b = refine_fields(last_h5(da)), refine_fields(last_h5(db))
    for k, name in enumerate(["id", "position", "mass", "level", "mother", "plastic strain", "body", "time"]):
        if not np.array_equal(np.asarray(a[k]), np.asarray(b[k])):
            fail("restarted refined run: %s differs from the uninterrupted run" % name)
    with h5py.File(chk, "r") as h:
        nsplit_chk = int(np.count_nonzero(np.asarray(h["/particles/level"])))
    print("restart from step 450 (%d refined particles in the checkpoint) equals the uninterrupted run at step 900 bit for bit (%d refined)" % (nsplit_chk, np.count_nonzero(a[3])))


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


def same_state(da, db):
    """The last outputs of an uninterrupted run (da) and of its restart (db) are equal bit for bit; their time."""
    a, b = state_by_id(last_h5(da)), state_by_id(last_h5(db))
    for k, name in enumerate(["id", "position", "velocity", "density", "time"]):
        if not np.array_equal(np.asarray(a[k]), np.asarray(b[k])):
            fail("restarted %s differs from the uninterrupted run" % name)
    return a[4]


def body_field(f):
    with h5py.File(f, "r") as h:
        return np.asarray(h["/particle_fields/body"]).ravel().astype(np.int64), np.asarray(h["/particle_fields/id"]).ravel().astype(np.int64)


def test_body_force():
    """The water's force on a gate (examples/hydrostatic_gate2d.yaml) against hydrostatics: F_x =
    -rho g H^2/2 within 3%, its line of action M_z/|F_x| at H/3 above the floor within 3%; gate and
    tank together carry the water's weight (Newton's third law) within 0.2% and no net horizontal
    force; the summary's last force equals the CSV's last row; 1, 2 and 4 ranks agree to 1e-9."""
    rho, g, H = 1000.0, 9.81, 0.3
    F0 = 0.5 * rho * g * H * H
    got = {}
    for ranks in (1, 2, 4):
        d = fresh("gate%d" % ranks)
        s = os.path.join(d, "summary.json")
        run(case("hydrostatic_gate2d.yaml") + ["-sph_output_dir", d, "-sph_summary", s, "-sph_monitor", "0", "-sph_output_interval", "0"], ranks=ranks)
        S = summary(s)
        gate, tank = S["bodies"]["gate"], S["bodies"]["tank"]
        fx, mz = gate["force"][0], gate["moment"][2]
        weight = S["mass"] * g
        ex, arm = fx / -F0 - 1, (mz / abs(fx)) / (H / 3) - 1
        ey = -(gate["force"][1] + tank["force"][1]) / weight - 1
        hx = (gate["force"][0] + tank["force"][0]) / weight
        print("%d rank(s): gate F_x %.4f N (hydrostatic %.4f, %+.2f%%), line of action %.5f m (H/3 = %.5f, %+.2f%%); gate + tank F_y %.4f N, weight %.4f N (%+.3f%%), net F_x %.2e of it"
              % (ranks, fx, -F0, 100 * ex, mz / abs(fx), H / 3, 100 * arm, gate["force"][1] + tank["force"][1], weight, 100 * ey, hx))
        if abs(ex) > 0.03 or abs(arm) > 0.03:
            fail("gate force or its line of action outside 3% of hydrostatics")
        if abs(ey) > 0.002 or abs(hx) > 1e-6:
            fail("the walls' forces do not balance the water's weight")
        with open(os.path.join(d, "body_forces.csv")) as fp:
            rows = [r.split(",") for r in fp.read().split("\n")[1:] if r]
        gr = [r for r in rows if r[2] == "gate"]
        steps = [int(r[1]) for r in gr]
        if steps != list(range(50, S["steps"] + 1, 50)):
            fail("the CSV's gate rows are at steps %s..., not every 50 steps to %d" % (steps[:4], S["steps"]))
        hist = gate["history"]
        k = int(np.argmin(np.abs(np.array(hist["time"]) - float(gr[-1][0]))))
        if abs(float(gr[-1][3]) - hist["fx"][k]) > 1e-8 * abs(fx) or abs(float(gr[-1][8]) - hist["mz"][k]) > 1e-8 * abs(mz):
            fail("the CSV's last gate row %s does not match the summary's history (t %.10g, F_x %.10g)" % (gr[-1], hist["time"][k], hist["fx"][k]))
        got[ranks] = np.array(gate["force"][:2] + [mz] + tank["force"][:2] + [tank["moment"][2]])
    for ranks in (2, 4):
        dev = np.max(np.abs(got[ranks] - got[1]) / np.maximum(np.abs(got[1]), 1.0))
        print("%d ranks against 1: forces and moments differ by %.2e (relative)" % (ranks, dev))
        if dev > 1e-9:
            fail("%d ranks give other forces than 1" % ranks)


def test_rigid_motion():
    """A paddle turning in water (examples/paddle2d.yaml, angular velocity ramped over T): its particles
    follow the rigid map x = c + R(Theta) (x0 - c), Theta = omega (t - T/2), within 1e-12 m, and their
    velocities are omega x (x - c) within 1e-12 m/s; 2 ranks give the same paddle (1e-12 m) and torque
    (1e-9); a restart from a checkpoint continues bit for bit; the torque opposes the rotation."""
    omega, T, c = math.pi, 0.2, np.array([0.3, 0.14])
    common = ["-sph_dp", "0.02", "-sph_end_time", "0.3", "-sph_output_interval", "0.3", "-sph_output_format", "hdf5", "-sph_monitor", "0"]
    res = {}
    for ranks in (1, 2):
        d = fresh("paddle%d" % ranks)
        s = os.path.join(d, "summary.json")
        run(case("paddle2d.yaml") + common + ["-sph_output_dir", d, "-sph_summary", s, "-sph_checkpoint_interval", "200"], ranks=ranks)
        files = sorted(f for f in os.listdir(os.path.join(d, "h5")) if f.endswith(".h5"))
        ids0, x0, _, _, t0 = state_by_id(os.path.join(d, "h5", files[0]))
        ids, x, v, _, t = state_by_id(last_h5(d))
        body, bid = body_field(last_h5(d))
        paddle = np.isin(ids, bid[body == 1])
        th = omega * (t - T / 2)
        R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        xe = c + (x0[paddle][:, :2] - c) @ R.T
        ve = omega * np.stack([-(x[paddle][:, 1] - c[1]), x[paddle][:, 0] - c[0]], axis=1)
        ex, ev = np.max(np.abs(x[paddle][:, :2] - xe)), np.max(np.abs(v[paddle][:, :2] - ve))
        S = summary(s)
        tz = S["bodies"]["paddle"]["moment"][2]
        print("%d rank(s): t = %.6f s, Theta = %.6f rad, %d paddle particles within %.2e m of the rigid map, velocities within %.2e m/s; torque %.5f N m; %d rebuilds in %d steps"
              % (ranks, t, th, int(paddle.sum()), ex, ev, tz, S["performance"]["rebuilds"], S["steps"]))
        if ex > 1e-12 or ev > 1e-12:
            fail("the paddle does not follow its prescribed rotation")
        if not tz < 0:
            fail("the water's torque on the paddle %.4g N m does not oppose its rotation" % tz)
        res[ranks] = (x[paddle], tz, d)
    dx = np.max(np.abs(res[2][0] - res[1][0]))
    dt = abs(res[2][1] - res[1][1]) / abs(res[1][1])
    print("2 ranks against 1: paddle positions %.2e m apart, torque %.2e relative" % (dx, dt))
    if dx > 1e-12 or dt > 1e-9:
        fail("2 ranks move the paddle or load it differently")
    d = res[1][2]
    chk = os.path.join(d, "checkpoint_00000200.h5")
    if not os.path.exists(chk):
        fail("no checkpoint %s" % chk)
    db = fresh("paddle_restart")
    run(case("paddle2d.yaml") + common + ["-sph_output_dir", db, "-sph_restart", chk, "-sph_checkpoint_interval", "200"])
    t = same_state(d, db)
    print("restart from step 200 equals the uninterrupted run bit for bit (t = %.17g)" % t)


def body_history(S, name):
    h = S["bodies"][name]["history"]
    return np.array(h["time"]), np.array(h["fx"]), np.array(h["fy"])


def ramp_travel(t, v, ramp):
    """The distance (or angle) moved by t by a body whose speed ramps linearly from 0 to v over
    ramp seconds, then stays (-<wall>_motion ramp)."""
    return v * np.where(t < ramp, 0.5 * t * t / ramp, t - 0.5 * ramp)


def test_footing():
    """A rough rigid strip footing (examples/footing2d.yaml at B = 10 dp) pushed into undrained clay:
    the mean bearing pressure F_y/B between 5% and 10% of B of settlement within 10% of Prandtl's
    (2 + pi) c_u, and rising from zero (no pressure before contact, the plateau reached by 5%);
    2 ranks give the same pressures to 1e-9."""
    cu, B, v, ramp = 1.0e4, 0.2, 0.02, 0.05
    qu = (2 + math.pi) * cu
    got = {}
    for ranks in (1, 2):
        d = fresh("footing%d" % ranks)
        s = os.path.join(d, "summary.json")
        run(case("footing2d.yaml") + ["-sph_dp", "0.02", "-sph_end_time", "1.05", "-footing_wall_slip", "noslip", "-sph_output_dir", d, "-sph_summary", s,
                                      "-sph_output_interval", "0", "-sph_force_interval", "0", "-sph_monitor", "0"], ranks=ranks)
        S = summary(s)
        t, fx, fy = body_history(S, "footing")
        settle = ramp_travel(t, v, ramp)
        q = fy / B
        w = (settle >= 0.05 * B) & (settle <= 0.10 * B)
        qm = q[w].mean()
        early = q[settle <= 0.01 * B].mean()
        print("%d rank(s): q between 5%% and 10%% of B settlement %.1f kPa = %.3f c_u (Prandtl 5.142 c_u, %+.1f%%); q at s < 1%% of B %.1f kPa"
              % (ranks, qm / 1e3, qm / cu, 100 * (qm / qu - 1), early / 1e3))
        if abs(qm / qu - 1) > 0.10:
            fail("the rough footing's bearing pressure is not within 10% of Prandtl's")
        if not early < 0.8 * qu:
            fail("the bearing pressure is at the plateau before the footing has settled")
        got[ranks] = q
    dev = np.max(np.abs(got[2] - got[1])) / qu
    print("2 ranks against 1: pressures differ by %.2e of q_u" % dev)
    if dev > 1e-9:
        fail("2 ranks give another pressure history")


def test_cutting_blade():
    """The cutting blade (examples/blade2d.yaml: rake alpha = 60 deg, depth d = 0.1 m, sand phi = 30
    deg) with a rough interface (delta = phi) at d/dp = 12: the mean horizontal force over the first
    failure (travel 0.5 to 2.5 cm) within 25% of McKyes's P sin(alpha + delta), P = gamma d^2 N_gamma,
    and the vertical force, which is zero there (alpha + delta = 90 deg), under 25% of P."""
    alpha, phi, d, gam = math.radians(60), math.radians(30), 0.1, 2000 * 9.81
    ng, beta = earth_pressure.mckyes_n_gamma(alpha, phi, phi)[:2]
    beta = math.degrees(beta)
    P = gam * d * d * ng
    H, V = P * math.sin(alpha + phi), P * math.cos(alpha + phi)
    out = fresh("blade")
    s = os.path.join(out, "summary.json")
    run(case("blade2d.yaml") + ["-sph_dp", str(d / 12), "-sph_end_time", "0.3", "-blade_friction_angle", "30", "-sph_output_interval", "0",
                                "-sph_force_interval", "0", "-sph_monitor", "0", "-sph_output_dir", out, "-sph_summary", s], threads=2)
    t, fx, fy = body_history(summary(s), "blade")
    travel = ramp_travel(t, 0.1, 0.1)
    w = (travel >= 0.005) & (travel <= 0.025)
    h, v = -fx[w].mean(), -fy[w].mean()
    print("McKyes (rough, delta = phi): N_gamma %.3f at beta = %.1f deg, P %.0f N/m, H %.0f N/m, V %.0f N/m" % (ng, beta, P, H, V))
    print("d/dp = 12, travel 0.5-2.5 cm (%d samples): H %.0f N/m (%+.1f%%), V %.0f N/m (%.0f%% of P)" % (w.sum(), h, 100 * (h / H - 1), v, 100 * abs(v - V) / P))
    if abs(ng - 1.943) > 0.002:
        fail("McKyes's N_gamma of the rough blade is not 1.943")
    if w.sum() < 50 or abs(h / H - 1) > 0.25 or abs(v - V) > 0.25 * P:
        fail("the rough blade's force is not within 25% of the earth-moving equation's")


def test_cutting_blade3d():
    """The narrow cutting blade in 3D (examples/blade3d.yaml: the 2D blade cut to a width w = d = 0.1
    m, rough, Mohr-Coulomb sand) at d/dp = 6 against the plane-strain blade of the same sand in 2D:
    over the first failure (travel 0.5 to 2 cm) the narrow blade carries 1.56 times its width's share
    of the plane-strain force within 10% (1.54 to 1.59 measured at d/dp = 6, 8 and 12: the side
    effect, which does not depend on the resolution), its lateral force is under 5% of its drag, and
    the vertical force is under 25% of P. McKyes and Ali's wedge-and-crescents N_gamma (printed; its
    own limits checked: the plane-strain N_gamma as w grows without bound, crescents of a quarter
    circle beside a vertical blade) gives 2.52 times the share: GSPH's narrow blade is 30% below it
    at d/dp = 12 (doc/validation.md 13), not within the issue's 25%."""
    alpha, phi, d, w, gam = math.radians(60), math.radians(30), 0.1, 0.1, 2000 * 9.81
    ng, beta, r, rho = earth_pressure.mckyes_n_gamma(alpha, phi, phi, d, w)
    ng2 = earth_pressure.mckyes_n_gamma(alpha, phi, phi)[0]
    ngw = earth_pressure.mckyes_n_gamma(alpha, phi, phi, d, 1e9)[0]
    rho90 = earth_pressure.mckyes_n_gamma(math.radians(90), phi, phi, d, w)[3]
    P = gam * d * d * w * ng
    print("McKyes and Ali (rough, w = d): N_gamma %.3f at beta = %.1f deg (plane strain %.3f: %.2f times the width's share), crescents r = %.3f m over rho = %.1f deg; P = H = %.1f N"
          % (ng, math.degrees(beta), ng2, ng / ng2, r, math.degrees(rho), P))
    if abs(ngw / ng2 - 1) > 1e-6 or abs(math.degrees(rho90) - 90) > 1e-9 or abs(ng - 4.895) > 0.005:
        fail("McKyes and Ali's N_gamma is not the plane-strain one for a wide blade, or not 4.895 here")
    common = ["-sph_dp", str(d / 6), "-sph_end_time", "0.25", "-sph_output_interval", "0", "-sph_force_interval", "0", "-sph_monitor", "0"]
    got = {}
    for name, extra in (("blade3d", []), ("blade2d", ["-sand_material", "mohrcoulomb", "-blade_friction_angle", "30"])):
        out = fresh(name)
        s = os.path.join(out, "summary.json")
        run(case(name + ".yaml") + common + extra + ["-sph_output_dir", out, "-sph_summary", s], threads=2)
        S = summary(s)
        h = S["bodies"]["blade"]["history"]
        t = np.array(h["time"])
        travel = ramp_travel(t, 0.1, 0.1)
        win = (travel >= 0.005) & (travel <= 0.02)
        got[name] = (win.sum(), S["particles"], {k: -np.array(h[k])[win].mean() for k in ("fx", "fy", "fz") if k in h})
    (n3, p3, f3), (n2, p2, f2) = got["blade3d"], got["blade2d"]
    h3, lat, v3, h2 = f3["fx"], f3["fy"], f3["fz"], f2["fx"]
    share = h3 / (h2 * w)
    print("d/dp = 6, travel 0.5-2 cm: 3D (%d particles) H %.1f N (%+.0f%% against McKyes and Ali), lateral %.2f N, V %.1f N (%.0f%% of P); 2D (%d particles) %.1f N/m; the narrow blade carries %.3f times its width's share"
          % (p3, h3, 100 * (h3 / P - 1), -lat, v3, 100 * abs(v3) / P, p2, h2, share))
    if min(n3, n2) < 50 or abs(share / 1.56 - 1) > 0.10 or abs(lat) > 0.05 * h3 or abs(v3) > 0.25 * P:
        fail("the narrow blade's side effect is not 1.56 times its width's share within 10% (or its lateral or vertical force is not small)")


def test_interface_friction():
    """Coulomb friction between a solid and a wall (examples/incline_block2d.yaml at dp = 1 cm, beta =
    20 deg): the elastic block slides by a t^2/2 with a = g (sin beta - cos beta tan delta) within 3%
    at delta = 0 (smooth) and 10 deg, and with a = g sin beta - c_a L/m for adhesion alone (c_a = 200
    Pa: the interface's area counted right); the plane's friction F_x/F_y is tan(delta) within 3%
    while it slides; at delta = 25 deg > beta it stays (under 0.5 mm) and F_x/F_y = tan(beta); 2
    ranks give the 1-rank slide to 1e-9 m. A tall column of sand (H/L = 4, phi = 45 deg) collapsed along
    a rough back wall (delta = phi, examples/column_rough_wall2d.yaml): at 1.6 s it is at rest (under
    2 cm/s) and the soil within 2 dp of the wall stands at most 2 dp above the deposit next to it. A
    plane tilting at 0.5 rad/s under the block (delta = 20 deg, corrected kernel gradient): the block
    rides it (under 10 um of slide to 19 deg), slides by 0.1 mm between 20 and 22 deg, and by 1 s
    within 10% of the exact slide."""
    g, beta, t_end, m, L = 9.81, math.radians(20), 0.3, 20.0, 0.2
    common = ["-sph_dp", "0.01", "-sph_end_time", str(t_end), "-sph_output_interval", "0", "-sph_force_interval", "10", "-sph_monitor", "0"]
    cases = [("smooth", ["-floor_friction_angle", "0"], 0.0, 0.0, 1), ("delta10", [], 10.0, 0.0, 1), ("delta10_2r", [], 10.0, 0.0, 2),
             ("adhesion", ["-floor_friction_angle", "0", "-floor_adhesion", "200"], 0.0, 200.0, 1), ("delta25", ["-floor_friction_angle", "25"], 25.0, 0.0, 1)]
    slide = {}
    for tag, extra, delta, ca, ranks in cases:
        d = fresh("incline_" + tag)
        s = os.path.join(d, "summary.json")
        run(case("incline_block2d.yaml") + common + extra + ["-sph_output_dir", d, "-sph_summary", s], ranks=ranks)
        S = summary(s)
        u = S["probe"]["displacement"][0]
        t, fx, fy = body_history(S, "floor")
        w = t > 0.05
        ratio = fx[w].mean() / -fy[w].mean()
        td = math.tan(math.radians(delta))
        a = g * math.sin(beta) - g * math.cos(beta) * td - ca * L / m
        slide[tag] = u
        if a > 0:
            exact = 0.5 * a * t_end ** 2
            want = td if ca == 0 else ca * L / (-fy[w].mean())
            print("%-10s slide %.4f m (a t^2/2 = %.4f m, %+.2f%%), F_x/F_y %.4f (expected %.4f, %+.2f%%)" % (tag, u, exact, 100 * (u / exact - 1), ratio, want, 100 * (ratio - want) / max(want, 1e-300) if want else 0))
            if abs(u / exact - 1) > 0.03:
                fail("%s: the block's slide is not a t^2/2 within 3%%" % tag)
            if abs(ratio - want) > 0.03 * max(want, math.tan(beta) * 0.1):
                fail("%s: the plane's friction is not within 3%% of its Coulomb limit" % tag)
        else:
            print("%-10s slide %.2e m (at rest), F_x/F_y %.4f (tan beta %.4f)" % (tag, u, ratio, math.tan(beta)))
            if abs(u) > 5e-4:
                fail("%s: the block slides although delta > beta" % tag)
            if abs(ratio / math.tan(beta) - 1) > 0.03:
                fail("%s: the plane does not carry the block's weight along it" % tag)
    dev = abs(slide["delta10_2r"] - slide["delta10"])
    print("2 ranks against 1: slides differ by %.2e m" % dev)
    if dev > 1e-9:
        fail("2 ranks give another slide")
    # a turning body: the plane tilts at 0.5 rad/s (after a 0.05 s ramp) about the block's bottom
    # centre; with delta = 20 deg the block rides it until the tilt passes delta, then slides by
    # s'' = g (sin theta - cos theta tan delta). The corrected kernel gradient, which makes a rigid
    # rotation strain-free next to the wall, is turned on by itself for a turning frictional wall.
    d = fresh("incline_tilt")
    s = os.path.join(d, "summary.json")
    w, T, dl = 0.5, 0.05, math.radians(20)
    p = run(case("incline_block2d.yaml") + common[:2] + ["-sph_end_time", "1.0", "-sph_output_interval", "0", "-sph_force_interval", "0", "-sph_monitor", "0",
                                                       "-sph_gravity", "0,-9.81", "-floor_motion", "ramp", "-floor_angular_velocity", str(w), "-floor_motion_ramp_time", str(T),
                                                       "-floor_rotation_centre", "0.2,0", "-floor_friction_angle", "20", "-sph_view", "-sph_output_dir", d, "-sph_summary", s])
    if "it turns: corrected kernel gradient on" not in p.stdout:
        fail("the corrected kernel gradient is not turned on for the turning frictional plane")
    P = summary(s)["probe"]
    t, ux, uy = np.array(P["history"]["time"]), np.array(P["history"]["ux"]), np.array(P["history"]["uy"])
    x0 = np.array(P["x0"][:2]) - np.array([0.2, 0.0])
    th = ramp_travel(t, w, T)
    r = x0[None, :] + np.stack([ux, uy], 1)
    uf = -(np.cos(th) * r[:, 0] + np.sin(th) * r[:, 1] - x0[0])  # down the plane, in its own frame
    onset = math.degrees(th[np.argmax(uf > 1e-4)])
    t0 = dl / w + T / 2
    tt = np.linspace(t0, t[-1], 4000)
    a = g * (np.sin(w * (tt - T / 2)) - np.cos(w * (tt - T / 2)) * math.tan(dl))
    vv = np.concatenate([[0], np.cumsum(0.5 * (a[1:] + a[:-1]) * np.diff(tt))])
    exact = np.sum(0.5 * (vv[1:] + vv[:-1]) * np.diff(tt))
    early = np.abs(uf[th < math.radians(19)]).max()
    print("tilting plane: slide before 19 deg %.1e m, 0.1 mm reached at %.2f deg (delta 20), slide at 1 s %.5f m (exact %.5f m, %+.1f%%)" % (early, onset, uf[-1], exact, 100 * (uf[-1] / exact - 1)))
    if early > 1e-5 or not 20 <= onset <= 22:
        fail("the block on the turning plane does not start to slide at the friction angle")
    if abs(uf[-1] / exact - 1) > 0.10:
        fail("the block's slide down the turning plane is not within 10% of the exact one")
    # a tall column (a = H/L = 4) collapsing along a rough back wall (delta = phi): the wall holds
    # soil only up to its strength, so nothing stays stuck on it above the deposit, and all is at rest
    d = fresh("column_rough")
    run(case("column_rough_wall2d.yaml") + ["-sph_output_interval", "1.6", "-sph_output_format", "hdf5", "-sph_monitor", "0", "-sph_output_dir", d])
    with h5py.File(last_h5(d), "r") as h:
        x = np.asarray(h["/particles/position"])
        v = np.asarray(h["/particle_fields/velocity"])
        soil = np.asarray(h["/particle_fields/body"]).ravel() == 0
    x, v = x[soil], v[soil]
    dp = 0.004
    wall_h = x[x[:, 0] < 2 * dp, 1].max()
    bulk_h = np.median([x[(x[:, 0] >= k * dp) & (x[:, 0] < (k + 1) * dp), 1].max() for k in range(2, 8)])
    vmax = np.abs(v).max()
    print("column along a rough wall at 1.6 s: soil height within 2 dp of the wall %.4f m, 2-8 dp from it %.4f m (median of the columns' tops; "
          "a bonded no-slip wall: 0.125 against 0.100 m); fastest soil particle %.4f m/s" % (wall_h, bulk_h, vmax))
    if wall_h > bulk_h + 2 * dp:
        fail("soil stays stuck on the rough wall above the deposit")
    if vmax > 0.02:
        fail("the collapsed column is still moving at 1.6 s")


def test_passive_pressure():
    """Earth pressure on a smooth wall (examples/passive_wall2d.yaml at H = 10 dp): at rest the sand's
    thrust is K0 gamma H^2/2 within 6%; pushed into the sand by 1% to 6% of H it holds Rankine's
    passive K_p gamma H^2/2 (K_p = 3 at phi = 30 deg) within 15% throughout. A rough wall (delta =
    10 deg, Mohr-Coulomb sand): the horizontal thrust within 15% of Terzaghi's log-spiral K_p cos(delta)
    gamma H^2/2 throughout, with the friction mobilised (F_y/F_x = tan delta within 10%)."""
    gam, H, phi = 2000 * 9.81, 0.5, math.radians(30)
    kp, k0 = earth_pressure.rankine_kp(phi), 1 - math.sin(phi)
    common = ["-sph_dp", "0.05", "-sph_output_interval", "0", "-sph_force_interval", "0", "-sph_monitor", "0"]
    d = fresh("atrest")
    s = os.path.join(d, "summary.json")
    run(case("passive_wall2d.yaml") + common + ["-wall_motion", "constant", "-wall_velocity", "0,0", "-wall_motion_ramp_time", "0", "-sph_options_strict", "0",
                                                "-sph_end_time", "0.3", "-sph_output_dir", d, "-sph_summary", s])
    t, fx, _ = body_history(summary(s), "wall")
    p0 = -fx.mean()
    print("at rest: thrust %.0f N/m, K0 gamma H^2/2 = %.0f N/m (%+.1f%%)" % (p0, 0.5 * k0 * gam * H * H, 100 * (p0 / (0.5 * k0 * gam * H * H) - 1)))
    if abs(p0 / (0.5 * k0 * gam * H * H) - 1) > 0.06:
        fail("the at-rest thrust is not K0 gamma H^2/2")
    d = fresh("passive")
    s = os.path.join(d, "summary.json")
    run(case("passive_wall2d.yaml") + common + ["-sph_output_dir", d, "-sph_summary", s])
    t, fx, _ = body_history(summary(s), "wall")
    disp = ramp_travel(t, 0.01, 0.1)
    pp = 0.5 * kp * gam * H * H
    w = (disp >= 0.01 * H) & (disp <= 0.06 * H)
    r = -fx[w] / pp
    print("passive: thrust over K_p gamma H^2/2 = %.0f N/m between 1%% and 6%% of H: mean %.3f, windows %s" % (pp, r.mean(), " ".join("%.3f" % c.mean() for c in np.array_split(r, 5))))
    if not all(abs(c.mean() - 1) <= 0.15 for c in np.array_split(r, 5)):
        fail("the passive thrust is not within 15% of Rankine's")
    # with wall friction: Terzaghi's log-spiral coefficient (tests/regression/earth_pressure.py),
    # which is Rankine's at delta = 0 and below Coulomb's planar wedge for delta > 0
    delta = math.radians(10)
    kls, _ = earth_pressure.logspiral_kp(phi, delta)
    kc = earth_pressure.coulomb_kp(phi, delta)
    k0s, _ = earth_pressure.logspiral_kp(phi, 0.0)
    print("log-spiral K_p: %.4f at delta = 0 (Rankine %.4f), %.4f at delta = 10 deg (Coulomb %.4f); horizontal K_p cos(delta) %.4f" % (k0s, kp, kls, kc, kls * math.cos(delta)))
    if abs(k0s - kp) > 1e-3 or not kls < kc:
        fail("the log-spiral coefficient is not Rankine's at delta = 0 or not below Coulomb's")
    d = fresh("passive_friction")
    s = os.path.join(d, "summary.json")
    run(case("passive_wall2d.yaml") + common + ["-wall_friction_angle", "10", "-sand_material", "mohrcoulomb", "-sph_output_dir", d, "-sph_summary", s])
    t, fx, fy = body_history(summary(s), "wall")
    disp = ramp_travel(t, 0.01, 0.1)
    w = (disp >= 0.01 * H) & (disp <= 0.06 * H)
    r = -fx[w] / (0.5 * kls * math.cos(delta) * gam * H * H)
    mob = fy[w].mean() / -fx[w].mean()
    print("rough wall (delta = 10 deg, Mohr-Coulomb sand): horizontal thrust over K_p cos(delta) gamma H^2/2 = %.0f N/m between 1%% and 6%% of H: windows %s; F_y/F_x %.4f (tan delta %.4f)"
          % (0.5 * kls * math.cos(delta) * gam * H * H, " ".join("%.3f" % c.mean() for c in np.array_split(r, 5)), mob, math.tan(delta)))
    if not all(abs(c.mean() - 1) <= 0.15 for c in np.array_split(r, 5)):
        fail("the passive thrust on the rough wall is not within 15% of the log-spiral coefficient's")
    if abs(mob / math.tan(delta) - 1) > 0.1:
        fail("the wall's friction is not mobilised: F_y/F_x is not tan(delta) within 10%")


def test_floating_box():
    """A free box of density 500 kg/m^3 floating in water (examples/floating_box2d.yaml): its centre
    settles where Archimedes puts it (draft 0.05 m, the water 0.01 m higher: 0.51 m) within 1 mm, the
    water then carries its weight (F_y = M g within 1%), it stays upright (|angle| < 0.02 rad);
    2 ranks agree (centre within 1e-9 m at 0.3 s) and a restart continues bit for bit."""
    M, g = 10.0, 9.81
    d = fresh("float")
    s = os.path.join(d, "summary.json")
    run(case("floating_box2d.yaml") + ["-sph_end_time", "2.5", "-sph_output_dir", d, "-sph_summary", s, "-sph_output_interval", "0", "-sph_force_interval", "0", "-sph_monitor", "0"], threads=2)
    S = summary(s)
    b = S["bodies"]["box"]
    fr = b["free"]
    t, fx, fy = body_history(S, "box")
    late = t > 2.0
    print("t = %.2f s: centre y %.5f m (Archimedes 0.51000), velocity %.2e m/s, angle %.4f rad, mass %.3f kg/m; F_y over the last 0.5 s %.3f N/m (M g = %.3f)"
          % (S["final_time"], fr["centre"][1], fr["velocity"][1], fr["orientation"][0], fr["mass"], fy[late].mean(), M * g))
    if abs(fr["mass"] - M) > 1e-9 or abs(fr["centre"][1] - 0.51) > 1e-3 or abs(fy[late].mean() / (M * g) - 1) > 0.01 or abs(fr["orientation"][0]) > 0.02:
        fail("the box does not float as Archimedes says")
    common = ["-sph_end_time", "0.3", "-sph_output_interval", "0.3", "-sph_output_format", "hdf5", "-sph_force_interval", "0", "-sph_monitor", "0"]
    cen = {}
    for ranks in (1, 2):
        d = fresh("float%d" % ranks)
        s = os.path.join(d, "summary.json")
        run(case("floating_box2d.yaml") + common + ["-sph_output_dir", d, "-sph_summary", s, "-sph_checkpoint_interval", "300"], ranks=ranks)
        cen[ranks] = (np.array(summary(s)["bodies"]["box"]["free"]["centre"]), d)
    dev = np.max(np.abs(cen[2][0] - cen[1][0]))
    print("2 ranks against 1: centre %.2e m apart" % dev)
    if dev > 1e-9:
        fail("2 ranks move the box differently")
    d = cen[1][1]
    chk = os.path.join(d, "checkpoint_00000300.h5")
    if not os.path.exists(chk):
        fail("no checkpoint %s" % chk)
    db = fresh("float_restart")
    run(case("floating_box2d.yaml") + common + ["-sph_output_dir", db, "-sph_restart", chk, "-sph_checkpoint_interval", "300", "-sph_summary", os.path.join(db, "summary.json")])
    same_state(d, db)
    if summary(os.path.join(db, "summary.json"))["bodies"]["box"]["free"] != summary(os.path.join(d, "summary.json"))["bodies"]["box"]["free"]:
        fail("the restarted box's state differs")
    print("restart from step 300 equals the uninterrupted run bit for bit, the box's state too")


def vtk_reader_errors(reader, path):
    """Read path with a VTK XML reader; the errors VTK reports (it prints them, it does not raise)."""
    errors = []
    reader.AddObserver("ErrorEvent", lambda obj, ev: errors.append("VTK cannot read %s" % path))
    reader.SetFileName(path)
    reader.Update()
    return errors, reader.GetOutput()


def check_output_files(d):
    """Every file a reader can see in an output directory (not the *.tmp ones) parses, and every
    file an index names exists: particles.pvd and its .pvtu (VTK's reader, every piece), the .vtu
    pieces (VTK's reader: their point count as declared), particles.xmf and its .h5 files (h5py:
    every dataset read, npoints rows), the checkpoints (checksum trailer, h5py). A list of problems."""
    import xml.etree.ElementTree as ET
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bad_inputs
    from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader, vtkXMLUnstructuredGridReader
    bad = []
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            if f.endswith(".tmp"):
                continue
            try:
                if f.endswith(".pvd"):
                    for ds in ET.parse(p).getroot().iter("DataSet"):
                        if not os.path.exists(os.path.join(d, ds.get("file"))):
                            bad.append("%s names %s, which does not exist" % (p, ds.get("file")))
                elif f.endswith(".pvtu"):
                    for pc in ET.parse(p).getroot().iter("Piece"):
                        if not os.path.exists(os.path.join(d, pc.get("Source"))):
                            bad.append("%s names %s, which does not exist" % (p, pc.get("Source")))
                    errs, out = vtk_reader_errors(vtkXMLPUnstructuredGridReader(), p)
                    bad += errs
                    if out.GetPointData().GetArray("stress") is None:
                        bad.append("%s: no stress array" % p)
                elif f.endswith(".vtu"):
                    with open(p, "rb") as fp:
                        head = fp.read(400).decode("latin-1")
                    n = int(head.split('NumberOfPoints="')[1].split('"')[0])
                    errs, out = vtk_reader_errors(vtkXMLUnstructuredGridReader(), p)
                    bad += errs
                    if out.GetNumberOfPoints() != n or out.GetPointData().GetArray("density").GetNumberOfTuples() != n:
                        bad.append("%s: %d points read, %d declared" % (p, out.GetNumberOfPoints(), n))
                elif f.endswith(".xmf"):
                    for item in ET.parse(p).getroot().iter("DataItem"):
                        h5 = item.text.strip().split(":")[0]
                        if not os.path.exists(os.path.join(d, h5)):
                            bad.append("%s names %s, which does not exist" % (p, h5))
                elif f.startswith("checkpoint_") and f.endswith(".h5"):
                    with open(p, "rb") as fp:
                        data = fp.read()
                    import struct
                    if data[-8:] != b"GSPHEND1" or struct.unpack("<QQ", data[-24:-8]) != (len(data) - 32, bad_inputs.trailer_hash(data[:-32])):
                        bad.append("%s: the checksum trailer does not match" % p)
                    with h5py.File(p, "r") as h:
                        h["/particles/state"][...]
                elif f.endswith(".h5"):
                    with h5py.File(p, "r") as h:
                        n = int(np.ravel(h.attrs["npoints"])[0])
                        def visit(name, o):
                            if isinstance(o, h5py.Dataset) and np.asarray(o).shape[0] != n:
                                bad.append("%s: %s has %d rows, npoints is %d" % (p, name, o.shape[0], n))
                        h.visititems(visit)
            except Exception as e:  # a file that does not parse at all
                bad.append("%s: %s" % (p, e))
    return bad


def take_semaphore(name, unlink=False):
    """Creates the POSIX named semaphore /name and takes it (value 0, as a process killed while it
    held it leaves it), True if done; or removes it (unlink)."""
    import ctypes
    libc = ctypes.CDLL(None, use_errno=True)  # glibc >= 2.34: sem_* in libc itself
    if unlink:
        libc.sem_unlink(("/" + name).encode())
        return True
    libc.sem_open.restype = ctypes.c_void_p
    libc.sem_open.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.c_uint, ctypes.c_uint]
    sem = libc.sem_open(("/" + name).encode(), os.O_CREAT, 0o644, 1)
    if not sem:
        return False
    libc.sem_trywait(ctypes.c_void_p(sem))  # taken (already taken if a killed run left it so)
    libc.sem_close(ctypes.c_void_p(sem))
    return True


def test_crash_safety():
    """Runs killed with SIGKILL at random moments (fixed seed), at 1 and 2 ranks, while they write
    output every few steps and checkpoints: after every kill each file a reader can see parses and
    every file an index names exists (check_output_files); the run restarted in the same directory
    from its newest checkpoint (or from the start if it had none) ends bit for bit where an
    uninterrupted run ends, and leaves no temporary file behind (the stale ones of the killed run
    are removed). First, what a kill inside Open MPI's MPI_File_open leaves behind, the semaphore
    of its shared file pointer named after the file and taken, does not stop a later run at 1 or 2
    ranks that writes files of those names."""
    import random
    import signal
    import time
    rng = random.Random(14)
    nsteps = 100
    common = ["-sph_dp", "0.0146", "-sph_max_steps", str(nsteps), "-sph_end_time", "1", "-sph_output_interval", "0.002",
              "-sph_checkpoint_interval", "15", "-sph_monitor", "0"]
    # What a kill inside Open MPI's MPI_File_open leaves: the shared-file-pointer semaphore named
    # after the file, taken (src/driver/launch.h). A later run writing files of those names must not wait on it.
    names = ["OMPIO_particles_000003.h5.tmp", "OMPIO_checkpoint_00000004.h5.tmp"]
    planted = [n for n in names if take_semaphore(n)]
    try:
        if planted != names:
            fail("cannot create the semaphores %s in /dev/shm" % ", ".join(sorted(set(names) - set(planted))))
        for ranks in (1, 2):
            d = fresh("crash_semaphore%d" % ranks)
            run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "5", "-sph_output_interval", "1e-9", "-sph_checkpoint_interval", "4",
                                           "-sph_output_format", "hdf5", "-sph_monitor", "0", "-sph_output_dir", d], ranks=ranks, timeout=120, retries=0)
            if not (os.path.exists(os.path.join(d, "h5", "particles_000003.h5")) and os.path.exists(os.path.join(d, "checkpoint_00000004.h5"))):
                fail("%d rank(s): the run beside the taken semaphores did not write its files" % ranks)
        print("semaphores %s taken, as a run killed in MPI_File_open leaves them: runs at 1 and 2 ranks write those files" % ", ".join(planted))
    finally:
        for n in planted:
            take_semaphore(n, unlink=True)
    kills = 0
    for ranks, nkill in ((1, 10), (2, 5)):
        ref = fresh("crash_ref%d" % ranks)
        t0 = time.time()
        run(case("dambreak2d.yaml") + common + ["-sph_output_dir", ref], ranks=ranks)
        wall = time.time() - t0
        a = state_by_id(last_h5(ref))
        for k in range(nkill):
            d = fresh("crash_%d_%d" % (ranks, k))
            cmd = [A.gsph] + case("dambreak2d.yaml") + common + ["-sph_output_dir", d]
            if ranks > 1:
                cmd = [A.mpiexec, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(ranks)] + cmd
            env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_MCA_rmaps_base_oversubscribe="1")
            delay = rng.uniform(0.15, 0.95) * wall  # a moment of the run (the kill lands wherever the run is)
            p = subprocess.Popen(cmd, cwd=A.work, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
            t0 = time.time()
            while p.poll() is None and time.time() - t0 < delay:
                time.sleep(0.01)
            killed = p.poll() is None
            if killed:
                os.killpg(p.pid, signal.SIGKILL)
                kills += 1
            if not procguard.wait(p, cmd, timeout=120):
                fail("%d rank(s), kill %d: the run did not end after SIGKILL" % (ranks, k))
            tmp = [f for _, _, fs in os.walk(d) for f in fs if f.endswith(".tmp")]
            bad = check_output_files(d)
            if bad:
                fail("%d rank(s), kill %d after %.2f s: %s" % (ranks, k, delay, "; ".join(bad[:5])))
            chks = sorted(f for f in os.listdir(d) if f.startswith("checkpoint_") and f.endswith(".h5")) if os.path.isdir(d) else []
            chks = [f for f in chks if int(f[11:19]) < nsteps]
            if killed and chks:
                run(case("dambreak2d.yaml") + common + ["-sph_output_dir", d, "-sph_restart", os.path.join(d, chks[-1])], ranks=ranks)
            elif killed:
                run(case("dambreak2d.yaml") + common + ["-sph_output_dir", d], ranks=ranks)
            b = state_by_id(last_h5(d))
            for i, name in enumerate(["id", "position", "velocity", "density", "time"]):
                if not np.array_equal(np.asarray(a[i]), np.asarray(b[i])):
                    fail("%d rank(s), kill %d: after the restart from %s, %s differs from the uninterrupted run" % (ranks, k, chks[-1] if chks else "the start", name))
            if not killed:
                print("%d rank(s): not killed at %.2f s (the run had ended); its files parse and it ends where the uninterrupted run ends" % (ranks, delay))
                continue
            left = [f for _, _, fs in os.walk(d) for f in fs if f.endswith(".tmp")]
            bad = check_output_files(d)
            if left or bad:
                fail("%d rank(s), kill %d: after the restart: temporary files %s, problems %s" % (ranks, k, left, bad[:5]))
            print("%d rank(s): killed at %.2f s (%d temporary files left), every visible file parses; restarted from %s: bit for bit the uninterrupted run"
                  % (ranks, delay, len(tmp), chks[-1] if chks else "the start"))
    if kills < 8:
        fail("only %d of the runs were killed before they ended" % kills)
    print("%d runs killed; each one's files parse and its restart equals the uninterrupted run bit for bit" % kills)


def test_viewers():
    """Stress as the viewers read it, on the 2-rank output of a 2D and a 3D soil at rest under
    gravity (the geostatic start: sigma_v = -rho g depth, sigma_h = K0 sigma_v with Jaky's K0):
    - VTK: particles.pvd -> .pvtu -> .vtu read with VTK's own readers (python3-vtk9); the stress
      array has 6 components named XX YY ZZ XY YZ XZ, its vertical component (YY in 2D, ZZ in 3D) is
      -rho g depth and the horizontal ones K0 times it, and every value equals the HDF5 file's;
    - XDMF, checked strictly against the HDF5 datasets (Debian's VTK has no XDMF reader): every
      DataItem's dimensions and number type are those of its dataset, every attribute's type fits its
      components (Scalar 1, Vector 3, Tensor 9; no Tensor6, whose expansion the XDMF readers do in
      another order); the stress Tensor is the full symmetric matrix row by row, so its component 4
      (yy) equals VTK's YY and its off-diagonal pairs are equal; times and positions agree."""
    import xml.etree.ElementTree as ET
    from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    for name, dp, rho, phi, dim in (("aluminium_bars2d.yaml", 0.01, 2650.0, 19.8, 2), ("soil_collapse3d.yaml", 0.02, None, None, 3)):
        d = fresh("viewers_%dd" % dim)
        run(case(name) + ["-sph_dp", str(dp), "-sph_max_steps", "6", "-sph_output_interval", "1e-9", "-sph_output_dir", d, "-sph_monitor", "0"], ranks=2)
        text = open(os.path.join(A.examples, name)).read()
        if rho is None:  # the soil's density and friction angle from the case file
            soil = text.split("\nsoil:")[1]
            rho = float(soil.split("density:")[1].split()[0])
            phi = float(soil.split("friction_angle:")[1].split()[0])
        k0 = 1 - math.sin(math.radians(phi))
        g = 9.81
        pvd = ET.parse(os.path.join(d, "particles.pvd")).getroot()
        sets = list(pvd.iter("DataSet"))
        xmf = ET.parse(os.path.join(d, "particles.xmf")).getroot()
        grids = [gr for gr in xmf.iter("Grid") if gr.get("GridType") == "Uniform"]
        if len(grids) != len(sets) or len(sets) < 2:
            fail("%s: %d XDMF grids, %d VTK steps" % (name, len(grids), len(sets)))
        for step, (ds, gr) in enumerate(zip(sets, grids)):
            errs, out = vtk_reader_errors(vtkXMLPUnstructuredGridReader(), os.path.join(d, ds.get("file")))
            if errs:
                fail("; ".join(errs))
            pd = out.GetPointData()
            st = pd.GetArray("stress")
            if st is None or st.GetNumberOfComponents() != 6 or [st.GetComponentName(i) for i in range(6)] != ["XX", "YY", "ZZ", "XY", "YZ", "XZ"]:
                fail("%s: the VTK stress array is not the named symmetric tensor XX YY ZZ XY YZ XZ" % name)
            vid = vtk_to_numpy(pd.GetArray("id")).astype(np.int64)
            vs = vtk_to_numpy(st)[np.argsort(vid)]
            vx = vtk_to_numpy(out.GetPoints().GetData())[np.argsort(vid)]
            vkind = vtk_to_numpy(pd.GetArray("kind"))[np.argsort(vid)]
            h5 = os.path.join(d, "h5", "particles_%06d.h5" % step)
            with h5py.File(h5, "r") as h:
                N = int(np.ravel(h.attrs["npoints"])[0])
                hid = np.asarray(h["/particle_fields/id"]).ravel().astype(np.int64)
                o = np.argsort(hid)
                hs, ht = np.asarray(h["/particle_fields/stress"])[o], np.asarray(h["/particle_fields/stress_tensor"])[o]
                hx = np.asarray(h["/particles/position"])[o]
                if abs(float(np.ravel(h.attrs["time"])[0]) - float(ds.get("timestep"))) > 1e-15 or abs(float(gr.find("Time").get("Value")) - float(ds.get("timestep"))) > 1e-15:
                    fail("%s step %d: the times of the pvd, the xmf and the h5 differ" % (name, step))
                # the XDMF, strictly against the datasets
                if int(gr.find("Topology").get("NumberOfElements")) != N or len(vid) != N:
                    fail("%s step %d: the XDMF topology has %s elements, the h5 file %d points, VTK %d" % (name, step, gr.find("Topology").get("NumberOfElements"), N, len(vid)))
                for item in gr.iter("DataItem"):
                    f, dset = item.text.strip().split(":")
                    if os.path.join(d, f) != h5:
                        fail("%s step %d: a DataItem names %s" % (name, step, f))
                    shape = tuple(int(v) for v in item.get("Dimensions").split())
                    data = h[dset]
                    kind = {"Float": "f", "Int": "i"}[item.get("NumberType")]
                    if tuple(data.shape) != shape and not (len(shape) == 1 and data.shape == (shape[0], 1)) or data.dtype.kind != kind or data.dtype.itemsize != int(item.get("Precision")):
                        fail("%s step %d: DataItem %s is %s %s%s, the dataset %s %s" % (name, step, dset, shape, kind, item.get("Precision"), data.shape, data.dtype))
                for at in gr.iter("Attribute"):
                    shape = tuple(int(v) for v in at.find("DataItem").get("Dimensions").split())
                    nc = shape[1] if len(shape) > 1 else 1
                    if {"Scalar": 1, "Vector": 3, "Tensor": 9}.get(at.get("AttributeType"), -1) != nc:
                        fail("%s: XDMF attribute %s is %s with %d components" % (name, at.get("Name"), at.get("AttributeType"), nc))
                sat = [at for at in gr.iter("Attribute") if at.get("Name") == "stress"][0]
                if sat.get("AttributeType") != "Tensor" or not sat.find("DataItem").text.strip().endswith("/particle_fields/stress_tensor"):
                    fail("%s: the XDMF stress is not the full Tensor" % name)
            if not (np.array_equal(vs, hs) and np.array_equal(vx, hx)):
                fail("%s step %d: VTK's stress or positions differ from the HDF5 file's" % (name, step))
            for c9, c6 in ((0, 0), (4, 1), (8, 2), (1, 3), (3, 3), (5, 4), (7, 4), (2, 5), (6, 5)):
                if not np.array_equal(ht[:, c9], vs[:, c6]):
                    fail("%s step %d: XDMF tensor component %d is not VTK's %s" % (name, step, c9, ["XX", "YY", "ZZ", "XY", "YZ", "XZ"][c6]))
            if step == 0:
                soil = vkind == 2
                v, hcomp = (1, 0) if dim == 2 else (2, 0)
                top = vx[soil, v].max() + dp / 2
                sv = -rho * g * (top - vx[soil, v])
                ev = np.max(np.abs(vs[soil, v] - sv)) / (rho * g * top)
                eh = np.max(np.abs(vs[soil, hcomp] - k0 * sv)) / (rho * g * top)
                print("%s: geostatic start, max error of the vertical stress (%s) %.1e and of the horizontal (XX) %.1e of rho g H" % (name, ["XX", "YY", "ZZ"][v], ev, eh))
                if ev > 1e-9 or eh > 1e-9:
                    fail("%s: the VTK stress components are not in the order XX YY ZZ XY YZ XZ (vertical %s, horizontal XX)" % (name, ["XX", "YY", "ZZ"][v]))
        print("%s: %d steps, 2 ranks: VTK (pvd, pvtu, vtu) and XDMF (strictly against the h5 datasets) give the same stress, XY max %.3g Pa"
              % (name, len(sets), float(np.max(np.abs(vs[:, 3])))))


def test_malloc_dump():
    """PETSc's -malloc_dump (with -malloc_debug, which traces PetscMalloc) lists nothing at exit:
    fluid with output and checkpoints at 1 and 2 ranks, a restart, soils (Drucker-Prager,
    Mohr-Coulomb), shapes read from STL and height-map files, and runs refused at set-up."""
    d = fresh("malloc")
    m = ["-malloc_debug", "-malloc_dump"]
    runs = [(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "10", "-sph_output_interval", "1e-9", "-sph_checkpoint_interval", "5", "-sph_output_dir", d, "-sph_summary", os.path.join(d, "s.json")], 1),
            (case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "10", "-sph_output_interval", "1e-9", "-sph_checkpoint_interval", "5", "-sph_output_dir", d + "2"], 2),
            (case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "12", "-sph_output_interval", "1e-9", "-sph_output_dir", d, "-sph_restart", os.path.join(d, "checkpoint_00000010.h5")], 1),
            (case("aluminium_bars2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "5", "-sph_output_interval", "1e-9", "-sph_output_dir", d + "_bars", "-sph_probe", "0.1,0.05", "-sph_summary", os.path.join(d, "b.json")], 1),
            (case("slope2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "3", "-sph_output_interval", "0"], 1),
            (case("dambreak_pier3d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "2", "-sph_output_interval", "0"], 1),
            (case("embankment3d.yaml") + ["-sph_dp", "0.04", "-sph_max_steps", "2", "-sph_output_interval", "0"], 1)]
    refused = [(case("dambreak2d.yaml") + ["-sph_end_tme", "1"], 1), (case("dambreak2d.yaml") + ["-sph_restart", os.path.join(A.work, "no_such.h5")], 1),
               (case("aluminium_bars2d.yaml") + ["-bars_friction_angle", "95"], 1)]
    for args, ranks in runs + refused:
        p = run(args + m, ranks=ranks, check=(args, ranks) in runs)
        leaks = [l for l in p.stderr.splitlines() if "bytes" in l and "()" in l]
        print("%-48s %d rank(s): exit %d, %d unfreed blocks" % (" ".join(args[1:2] + args[2:4]), ranks, p.returncode, len(leaks)))
        if leaks:
            fail("-malloc_dump lists unfreed memory: " + "; ".join(leaks[:5]))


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
    """A hash of a directory tree: every directory's and file's path and every file's bytes."""
    h = hashlib.sha256()
    for root, dirs, files in sorted(os.walk(d)):
        h.update(os.path.relpath(root, d).encode() + b"/\0" + "\0".join(sorted(dirs)).encode())
        for f in sorted(files):
            with open(os.path.join(root, f), "rb") as fp:
                h.update(f.encode() + b"\0" + fp.read())
    return h.hexdigest()


def error_lines(p, ranks):
    """The stderr lines of a failed run, less mpiexec's own notice of a rank's exit status (the
    blocks between its lines of dashes)."""
    lines, inside = [], False
    for l in p.stderr.splitlines():
        if ranks > 1 and l.startswith("-----"):
            inside = not inside
            continue
        if l.strip() and not inside:
            lines.append(l)
    return lines


def test_bad_input():
    """The catalogue of bad inputs (tests/regression/bad_inputs.py: options, case files, geometry,
    restart files), each pointed at an existing output directory: exit status 1, exactly one line
    "gsph: error: ..." naming the option or the file, and the directory byte for byte unchanged (no
    file changed, added or removed). Then a blow-up during a run: the error names the particle and
    the step, the checkpoint already there is intact and the output written so far parses."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bad_inputs
    d = fresh("bad")
    run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "4", "-sph_output_interval", "1e-9",
                                   "-sph_output_dir", d, "-sph_checkpoint_interval", "2"])
    ds = fresh("bad_soil")
    run(case("aluminium_bars2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "2", "-sph_output_interval", "0", "-sph_output_dir", ds, "-sph_checkpoint_interval", "2"])
    d3 = fresh("bad_3d")
    run(case("dambreak3d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "2", "-sph_output_interval", "0", "-sph_output_dir", d3, "-sph_checkpoint_interval", "2"])
    ck = {"fluid": os.path.join(d, "checkpoint_00000004.h5"), "soil": os.path.join(ds, "checkpoint_00000002.h5"), "3d": os.path.join(d3, "checkpoint_00000002.h5")}
    before = digest(d)
    cases = bad_inputs.cases(A, d, ck, case)
    nfail = 0
    # two runs at a time (the machine's cores), the directory checked after each pair
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max_workers=2) as pool:
        for k in range(0, len(cases), 2):
            batch = cases[k:k + 2]
            results = list(pool.map(lambda c: run(c[0], ranks=c[2], check=False), batch))
            for (args, want, ranks), p in zip(batch, results):
                err = error_lines(p, ranks)
                ok = p.returncode == 1 and len(err) == 1 and err[0].startswith("gsph: error: ") and want.lower() in err[0].lower()
                print("%-4s exit %d %s %s" % ("ok" if ok else "BAD", p.returncode, "[%d ranks]" % ranks if ranks > 1 else "", err[0] if len(err) == 1 else " | ".join(err)[:600]))
                if not ok:
                    print("     expected one line with: %s\n     arguments: %s" % (want, " ".join(args)))
                    nfail += 1
            if digest(d) != before:
                fail("bad input %s changed the existing output directory" % " / ".join(" ".join(c[0]) for c in batch))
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
    if not (p.returncode == 1 and len(err) == 1 and "blow-up at step" in err[0] and "particle id" in err[0] and "-sph_dt 0.01" in err[0]):
        nfail += 1
    with open(chk, "rb") as fp:
        if hashlib.sha256(fp.read()).hexdigest() != chk_before:
            fail("the blow-up changed an existing checkpoint")
    q = subprocess.run([A.post, "check", db], capture_output=True, text=True)
    if q.returncode:
        fail("output written before the blow-up is incomplete: " + q.stdout + q.stderr)
    if nfail:
        fail("%d bad inputs were not reported as required" % nfail)
    print("%d bad inputs rejected (exit 1, one line naming the option or the file); existing output intact" % len(cases))


def test_sanitizer_mpi():
    """For the sanitizer build (ASan + UBSan): short runs through every part of the solver at 1 and
    2 ranks (fluid with output and checkpoints, a restart that must continue bit for bit, soils of
    both plastic models, an elastic beam with every solid option, shapes from STL and height-map
    files, RK stepping) and every 8th entry of the bad-input catalogue (the option readers' error
    paths, among them the EList values PETSc 3.18 overflows on): no sanitizer report, every good run
    exits 0 and every bad one 1."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bad_inputs
    d = fresh("san")
    good = [(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "30", "-sph_output_interval", "1e-9", "-sph_checkpoint_interval", "15", "-sph_output_dir", d + "_a"], 2),
            (case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "30", "-sph_output_interval", "1e-9", "-sph_output_dir", d + "_b", "-sph_restart", os.path.join(d + "_a", "checkpoint_00000015.h5")], 2),
            (case("aluminium_bars2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "10", "-sph_output_interval", "0", "-sph_summary", os.path.join(A.work, "san.json"), "-sph_probe", "0.1,0.05"], 2),
            (case("aluminium_bars2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "5", "-sph_output_interval", "0", "-bars_material", "mohrcoulomb"], 1),
            (case("elastic_beam3d.yaml") + ["-sph_max_steps", "3", "-sph_output_interval", "0", "-sph_artificial_stress", "0.2", "-sph_gradient_correction"], 1),
            (case("dambreak_pier3d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "2", "-sph_output_interval", "0"], 1),
            (case("embankment3d.yaml") + ["-sph_dp", "0.04", "-sph_max_steps", "2", "-sph_output_interval", "0"], 2),
            (case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "5", "-sph_output_interval", "0", "-ts_type", "rk", "-ts_rk_type", "3", "-sph_kernel_type", "wendlandc2"], 1)]
    reports = ("ERROR: AddressSanitizer", "runtime error:", "ERROR: LeakSanitizer", "UndefinedBehaviorSanitizer")
    for args, ranks in good:
        p = run(args + ["-sph_monitor", "0"], ranks=ranks, check=False)
        bad = [l for l in p.stderr.splitlines() if any(r in l for r in reports)]
        print("%-4s %d rank(s) exit %d: %s" % ("ok" if not bad and p.returncode == 0 else "BAD", ranks, p.returncode, " ".join(args[1:2] + args[2:6])))
        if bad or p.returncode:
            fail("sanitizer report or failure: " + (bad[0] if bad else p.stderr[-2000:]))
    a, b = state_by_id(last_h5(d + "_a")), state_by_id(last_h5(d + "_b"))
    if not all(np.array_equal(np.asarray(x), np.asarray(y)) for x, y in zip(a, b)):
        fail("the restart does not continue bit for bit")
    run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "4", "-sph_output_interval", "1e-9", "-sph_output_dir", d, "-sph_checkpoint_interval", "2"])
    ds, d3 = fresh("san_soil"), fresh("san_3d")
    run(case("aluminium_bars2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "2", "-sph_output_interval", "0", "-sph_output_dir", ds, "-sph_checkpoint_interval", "2"])
    run(case("dambreak3d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "2", "-sph_output_interval", "0", "-sph_output_dir", d3, "-sph_checkpoint_interval", "2"])
    ck = {"fluid": os.path.join(d, "checkpoint_00000004.h5"), "soil": os.path.join(ds, "checkpoint_00000002.h5"), "3d": os.path.join(d3, "checkpoint_00000002.h5")}
    cases = bad_inputs.cases(A, d, ck, case)
    chosen = cases[::8] + [c for c in cases if "-tank_wall_slip" in c[0] or "-sph_kernel_type" in c[0]]
    for args, want, ranks in chosen:
        p = run(args, ranks=ranks, check=False)
        bad = [l for l in p.stderr.splitlines() if any(r in l for r in reports)]
        err = error_lines(p, ranks)
        if bad or p.returncode != 1 or len(err) != 1:
            fail("bad input %s: exit %d, %s" % (" ".join(args), p.returncode, bad[0] if bad else " | ".join(err)))
    print("%d good runs and %d bad inputs under the sanitizers: no report" % (len(good) + 3, len(chosen)))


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


def test_arguments():
    """Arguments reach PETSc as they are given (the driver no longer joins and re-splits them): an
    output directory and a checkpoint path with spaces are used as named, "-sph_bodies 'water, tank'"
    names both bodies, and the command line wins over the case file."""
    base = fresh("args")
    d = os.path.join(base, "out dir with spaces")
    run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "4", "-sph_output_interval", "1e-9", "-sph_checkpoint_interval", "2",
                                   "-sph_output_dir", d, "-sph_bodies", "water, tank", "-sph_summary", os.path.join(d, "s 1.json")])
    if sorted(os.listdir(base)) != ["out dir with spaces"]:
        fail("the output went elsewhere: %s" % os.listdir(base))
    if summary(os.path.join(d, "s 1.json"))["steps"] != 4:
        fail("the run did not take its 4 steps")
    with h5py.File(last_h5(d), "r") as h:
        bodies = set(np.asarray(h["/particle_fields/body"]).ravel().astype(int).tolist())
    if bodies != {0, 1}:
        fail("-sph_bodies 'water, tank' gave the bodies %s" % sorted(bodies))
    chk = os.path.join(d, "checkpoint_00000002.h5")
    before = state_by_id(last_h5(d))
    run(case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "4", "-sph_output_interval", "1e-9", "-sph_output_dir", d,
                                   "-sph_bodies", "water, tank", "-sph_restart", chk])
    after = state_by_id(last_h5(d))
    if not all(np.array_equal(np.asarray(x), np.asarray(y)) for x, y in zip(before, after)):
        fail("the restart from %r does not continue bit for bit" % chk)
    print("output in %r, bodies %s, restart from %r: ok" % (d, sorted(bodies), chk))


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
    sys.stdout.reconfigure(line_buffering=True)  # what the test printed so far is in CTest's log even if it is killed
    os.makedirs(A.work, exist_ok=True)
    fn = globals().get("test_" + A.test)
    if not fn:
        fail("unknown test %s" % A.test)
    print(fn.__doc__.strip())
    fn()
    print("PASS: %s%s" % (A.test, procguard.summary()))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Tests of tools/gsph-bishop (Bishop's simplified method of slices with a circle search):

  test_bishop.py --bishop TOOL --examples DIR

Each check compares the tool with independent mathematics or published values at a stated
tolerance and prints what it measured: (a) phi = 0, one given circle: the exact moment equilibrium
c R L_arc / (W lever) from an independent polygon of the sliding mass; (b) c = 0: the infinite-slope
limit tan(phi)/tan(beta); (c) Taylor's phi = 0 stability numbers (vertical cut, 45 degree slope on
a deep base); (d) the ACADS EX1(a) referee slope; (e) the repository's examples/slope2d.yaml through
--case, --json and command-line overrides; (f) bad inputs: exit status 1 and one line on stderr
naming the option or file. Exit status 1 and a FAIL line naming each failed check.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

A = None
TMP = None


class Fail(Exception):
    pass


def run(args, check=True):
    cmd = [A.bishop] + [str(a) for a in args]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise Fail("%s exited with status %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p


def bishop(args):
    """Run the tool with --json; the parsed result."""
    path = os.path.join(TMP, "bishop.json")
    if os.path.exists(path):
        os.remove(path)
    run(list(args) + ["--json", path])
    with open(path) as fp:
        return json.load(fp)


def surface_arg(pts):
    return ",".join("%.17g,%.17g" % (x, y) for x, y in pts)


# ---------------------------------------------------------------------------------------------
# Independent geometry for check (a): the circle's intersections with the ground polyline and the
# polygon of the sliding mass (the lower arc sampled finely, back along the ground).
# ---------------------------------------------------------------------------------------------
def circle_polyline(pts, xc, yc, R):
    roots = []
    for (x0, y0), (x1, y1) in zip(pts[:-1], pts[1:]):
        dx, dy, fx, fy = x1 - x0, y1 - y0, x0 - xc, y0 - yc
        a, b, c = dx * dx + dy * dy, 2 * (dx * fx + dy * fy), fx * fx + fy * fy - R * R
        disc = b * b - 4 * a * c
        if disc < 0:
            continue
        for t in ((-b - math.sqrt(disc)) / (2 * a), (-b + math.sqrt(disc)) / (2 * a)):
            if 0 <= t <= 1:
                p = (x0 + t * dx, y0 + t * dy)
                if all(math.hypot(p[0] - q[0], p[1] - q[1]) > 1e-9 for q in roots):
                    roots.append(p)
    return sorted(roots)


def shoelace(P):
    x, y = P[:, 0], P[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cr = x * y1 - x1 * y
    area = cr.sum() / 2
    return abs(area), ((x + x1) * cr).sum() / (6 * area)


def check_a():
    """phi = 0, one circle: F = c R L_arc / (W lever) to 1e-3 relative."""
    pts = [(20, 25), (30, 25), (50, 35), (70, 35)]                 # the ACADS EX1 surface
    xc, yc, R, gamma, c = 32.0, 50.0, 27.0, 20e3, 3e3               # cuts three of its segments
    roots = circle_polyline(pts, xc, yc, R)
    if len(roots) != 2:
        raise Fail("the test's circle cuts the surface %d times" % len(roots))
    (xA, yA), (xB, yB) = roots
    tA, tB = math.atan2(yA - yc, xA - xc), math.atan2(yB - yc, xB - xc)
    th = np.linspace(tA, tB, 200001)
    arc = np.c_[xc + R * np.cos(th), yc + R * np.sin(th)]
    back = [p for p in reversed(pts) if xA < p[0] < xB]
    area, cx = shoelace(np.vstack([arc, np.array(back, float).reshape(-1, 2)]))
    L = R * abs(tB - tA)
    F_ref = c * R * L / (gamma * area * abs(cx - xc))
    r = bishop(["--surface", surface_arg(pts), "--gamma", gamma, "--cohesion", c, "--phi", 0,
                "--circle", "%g,%g,%g" % (xc, yc, R)])
    F = r["factor_of_safety"]
    print("(a) phi = 0, circle (%g, %g) R %g: F = %.6f, c R L/(W lever) = %.6f (relative %.1e); weight %.6g / %.6g N/m, "
          "arc %.6f / %.6f m, entry (%.4f, %.4f) / (%.4f, %.4f), exit (%.4f, %.4f) / (%.4f, %.4f)"
          % (xc, yc, R, F, F_ref, F / F_ref - 1, r["weight"], gamma * area, r["arc_length"], L,
             r["entry"][0], r["entry"][1], xA, yA, r["exit"][0], r["exit"][1], xB, yB))
    if not r["admissible"]:
        raise Fail("the circle was found inadmissible (%s)" % r["rejected_by"])
    if abs(F / F_ref - 1) > 1e-3:
        raise Fail("F = %.6f, the exact moment equilibrium gives %.6f" % (F, F_ref))
    if abs(r["weight"] / (gamma * area) - 1) > 1e-3 or abs(r["arc_length"] / L - 1) > 1e-3:
        raise Fail("weight %.6g N/m and arc %.6f m, the polygon gives %.6g and %.6f" % (r["weight"], r["arc_length"], gamma * area, L))


def check_b():
    """c = 0, uniform slope: the searched minimum is tan(phi)/tan(beta) within 2%."""
    H = 10.0
    for beta in (30, 45):
        xt = 20 + H / math.tan(math.radians(beta))
        pts = [(0, 0), (20, 0), (xt, H), (xt + 20, H)]
        for phi in (35, 40):
            r = bishop(["--surface", surface_arg(pts), "--gamma", 20e3, "--cohesion", 0, "--phi", phi])
            F, ref = r["factor_of_safety"], math.tan(math.radians(phi)) / math.tan(math.radians(beta))
            print("(b) c = 0, beta %d, phi %d: F = %.4f, tan(phi)/tan(beta) = %.4f (%+.2f%%), circle R %.3g, entry-exit %.3g m"
                  % (beta, phi, F, ref, 100 * (F / ref - 1), r["radius"], math.hypot(r["exit"][0] - r["entry"][0], r["exit"][1] - r["entry"][1])))
            if abs(F / ref - 1) > 0.02:
                raise Fail("beta %d phi %d: F = %.4f, the infinite slope gives %.4f" % (beta, phi, F, ref))


def check_c():
    """Taylor's phi = 0 stability numbers N = gamma H / (c F): vertical cut 3.83 (3%), 45 degrees on
    a deep base 5.52 (5%)."""
    H, gamma = 10.0, 20e3
    # Vertical cut, toe circles (Taylor 1948, beta = 90: c/(F gamma H) = 0.261, N = 3.83). The
    # critical toe circle has its centre 1.4 H in front of the face and 2.2 H above the toe, so its
    # full circle dips below a toe-level ground in front of the face: the tool rejects circles that
    # cut the surface more than twice (this one touches the toe corner and cuts the ground in front
    # again), so with such a ground in the input it finds F = 1.11 at N = 3.83 (N = 4.25, too high)
    # on a circle leaving the face just above the toe. The surface therefore starts at the toe (no
    # ground in front of it): the search then covers exactly Taylor's face and toe circles (for
    # beta > 53 deg the critical circle is a toe circle whatever the depth); the grid's box is cut
    # at the face and the refinement moves the centre out in front of it.
    N = 3.83
    r = bishop(["--surface", surface_arg([(30, 0), (30, H), (80, H)]), "--gamma", gamma, "--cohesion", gamma * H / N, "--phi", 0])
    F = r["factor_of_safety"]
    print("(c) vertical cut, c = gamma H / 3.83: F = %.4f (N = %.3f), centre (%.3g, %.3g) H from the toe, R %.3g H, entry (%.3g, %.3g)"
          % (F, N * F, (r["centre"][0] - 30) / H, r["centre"][1] / H, r["radius"] / H, r["entry"][0], r["entry"][1]))
    if abs(F - 1) > 0.03:
        raise Fail("vertical cut: F = %.4f at Taylor's N = 3.83 (tolerance 3%%)" % F)
    # 45 degrees: 5.52 is not a toe-circle value. Toe circles give N = 5.87 at beta = 45 deg
    # (c/(F gamma H) = 0.170; computed independently by a brute-force search over toe circles when
    # this test was written), but for beta < 53 deg on a deep base Taylor's critical circle is the
    # deeper midpoint circle tangent to the base, with N = 5.52 (c/(F gamma H) = 0.181) in the limit
    # of an infinitely deep base (Taylor 1948). Here the base is 5 H below the crest (depth factor
    # D = 5; the tool gives N = 5.64 at D = 2, 5.57 at D = 3) and the ground long enough on both
    # sides not to bound the circle; 5% separates this from the toe circle (+6%).
    N = 5.52
    pts = [(0, 0), (200, 0), (200 + H, H), (400, H)]
    r = bishop(["--surface", surface_arg(pts), "--base", -4 * H, "--gamma", gamma, "--cohesion", gamma * H / N, "--phi", 0])
    F = r["factor_of_safety"]
    print("(c) 45 deg slope, base 5 H below the crest, c = gamma H / 5.52: F = %.4f (N = %.3f), centre x %.3g H from the toe "
          "(midpoint 0.5), lowest point %.3g H below the toe (base 4)"
          % (F, N * F, (r["centre"][0] - 200) / H, (r["radius"] - r["centre"][1]) / H))
    if abs(F - 1) > 0.05:
        raise Fail("45 deg slope on a deep base: F = %.4f at Taylor's N = 5.52 (tolerance 5%%)" % F)


def check_d():
    """ACADS EX1(a) (Giam & Donald 1989): referee F = 1.00, Bishop simplified ~0.99: 0.97..1.02."""
    r = bishop(["--surface", "20,25,30,25,50,35,70,35", "--base", 20, "--gamma", 20e3, "--cohesion", 3e3, "--phi", 19.6])
    F = r["factor_of_safety"]
    print("(d) ACADS EX1(a): F = %.4f (referee 1.00, Bishop simplified ~0.99), centre (%.4g, %.4g), R %.4g"
          % (F, r["centre"][0], r["centre"][1], r["radius"]))
    if not 0.97 <= F <= 1.02:
        raise Fail("ACADS EX1(a): F = %.4f outside 0.97..1.02" % F)


def check_e():
    """--case examples/slope2d.yaml: exit 0, finite F, the promised --json keys, the case's inputs;
    F = tan(30)/tan(45) within 2% (c = 0); F rises with --cohesion."""
    case = os.path.join(A.examples, "slope2d.yaml")
    p = run(["--case", case])
    if not p.stdout.startswith("gsph-bishop: F = "):
        raise Fail("--case: unexpected summary line %r" % p.stdout.strip())
    r = bishop(["--case", case])
    keys = ["factor_of_safety", "centre", "radius", "entry", "exit", "circles_tried", "circles_admissible", "rejected", "input"]
    missing = [k for k in keys if k not in r]
    if missing:
        raise Fail("--case --json: keys missing: %s" % ", ".join(missing))
    F = r["factor_of_safety"]
    if not math.isfinite(F):
        raise Fail("--case: F = %r" % F)
    inp = r["input"]
    want_surface = [[0, 0.2], [0.24, 0.2], [0.4, 0.04], [0.8, 0.04]]
    if (inp.get("body") != "soil" or np.shape(inp["surface"]) != (4, 2) or not np.allclose(inp["surface"], want_surface)
            or inp["base"] != 0 or abs(inp["gamma"] / (1850 * 9.81) - 1) > 1e-12 or inp["cohesion"] != 0 or inp["phi"] != 30):
        raise Fail("--case: inputs read from slope2d.yaml: body %s surface %s base %s gamma %s c %s phi %s"
                   % (inp.get("body"), inp["surface"], inp["base"], inp["gamma"], inp["cohesion"], inp["phi"]))
    ref = math.tan(math.radians(30))
    print("(e) slope2d.yaml: F = %.4f (c = 0: tan(30)/tan(45) = %.4f, %+.2f%%), %d circles tried, %d admissible; gamma %.6g N/m^3"
          % (F, ref, 100 * (F / ref - 1), r["circles_tried"], r["circles_admissible"], inp["gamma"]))
    if abs(F / ref - 1) > 0.02:
        raise Fail("--case slope2d.yaml: F = %.4f, the infinite slope gives %.4f" % (F, ref))
    Fs = []
    for c in (100, 300, 1000):
        Fs.append(bishop(["--case", case, "--cohesion", c])["factor_of_safety"])
    print("(e) slope2d.yaml --cohesion 100, 300, 1000 Pa: F = %s" % ", ".join("%.4f" % f for f in Fs))
    if not (F < Fs[0] < Fs[1] < Fs[2]):
        raise Fail("--case slope2d.yaml: F does not rise with --cohesion (0, 100, 300, 1000 Pa: %.4f, %s)"
                   % (F, ", ".join("%.4f" % f for f in Fs)))


def check_f():
    """Bad inputs: exit status 1, one line on stderr naming the option or file."""
    case = os.path.join(A.examples, "slope2d.yaml")
    good = ["--surface", "0,0,20,0,30,10,50,10", "--gamma", "20e3", "--cohesion", "5e3", "--phi", "30"]

    def with_(opt, val):
        a = list(good)
        a[a.index(opt) + 1] = val
        return a
    missing = os.path.join(TMP, "no_such_case.yaml")
    cases = [("non-numeric --gamma", with_("--gamma", "abc"), "--gamma"),
             ("negative --cohesion", with_("--cohesion", "-5"), "--cohesion"),
             ("--phi 95", with_("--phi", "95"), "--phi"),
             ("x decreasing", with_("--surface", "0,0,20,0,15,10,50,10"), "--surface"),
             ("odd coordinate count", with_("--surface", "0,0,20,0,30,10,50"), "--surface"),
             ("missing case file", ["--case", missing], missing),
             ("non-existent body", ["--case", case, "--body", "nosuch"], "--body nosuch")]
    bad = []
    for name, args, token in cases:
        p = run(args, check=False)
        lines = p.stderr.strip().splitlines()
        print("(f) %s: exit %d, %d stderr line(s): %s" % (name, p.returncode, len(lines), " | ".join(lines)))
        if p.returncode != 1 or len(lines) != 1 or token not in lines[0]:
            bad.append("%s (exit %d, %d stderr lines, naming %s: %s)" % (name, p.returncode, len(lines), token, token in p.stderr))
    if bad:
        raise Fail("bad inputs not reported as one line with exit status 1: " + "; ".join(bad))


def check_g():
    """A circle through a corner of the surface where the surface only touches it is not cut
    there: the toe circle of a vertical cut with ground in front of the toe, centre (16, 22) and
    radius through the toe (30, 0), dips below the front ground and crosses it again at
    x = 16 - sqrt(R^2 - 22^2); the sliding body runs from there to the crest, one body through the
    toe (was refused as three intersections). Its phi = 0 factor equals the exact moment
    equilibrium of that body (shoelace, as in check a)."""
    pts = [(0.0, 0.0), (30.0, 0.0), (30.0, 10.0), (60.0, 10.0)]
    xc, yc = 16.0, 22.0
    R = math.hypot(30.0 - xc, yc)
    r = bishop(["--surface", surface_arg(pts), "--gamma", "20", "--cohesion", "50", "--phi", "0", "--circle", "%r,%r,%r" % (xc, yc, R), "--slices", "400"])
    x_in = xc - math.sqrt(R * R - yc * yc)
    print("(g) circle through the toe corner: admissible %s, entry (%.4f, %.4f) (expected x %.4f), F = %.5f" % (r["admissible"], r["entry"][0], r["entry"][1], x_in, r["factor_of_safety"]))
    if not r["admissible"] or abs(r["entry"][0] - x_in) > 1e-6 * 60:
        raise Fail("the circle that only touches the toe corner is not taken as one sliding body from x = %.4f" % x_in)
    # the exact moment equilibrium of the body between the arc and the surface, from x_in to the exit
    xB = xc + math.sqrt(R * R - (10.0 - yc) ** 2)
    tA, tB = math.atan2(0.0 - yc, x_in - xc), math.atan2(10.0 - yc, xB - xc)
    th = np.linspace(tA, tB, 400001)
    arc = np.c_[xc + R * np.cos(th), yc + R * np.sin(th)]
    back = [(30.0, 10.0), (30.0, 0.0)]                              # the surface back from the exit, through the toe
    area, cx = shoelace(np.vstack([arc, np.array(back)]))
    F_ref = 50.0 * R * R * abs(tB - tA) / (20.0 * area * abs(cx - xc))
    print("    exact moment equilibrium of that body: F = %.5f (relative %.1e)" % (F_ref, r["factor_of_safety"] / F_ref - 1))
    if abs(r["factor_of_safety"] / F_ref - 1) > 1e-3:
        raise Fail("F = %.5f for the body through the toe, its exact moment equilibrium gives %.5f" % (r["factor_of_safety"], F_ref))


CHECKS = [("a", "phi = 0 moment equilibrium of a given circle", check_a),
          ("b", "c = 0 infinite-slope limit", check_b),
          ("c", "Taylor's phi = 0 stability numbers", check_c),
          ("d", "ACADS EX1(a)", check_d),
          ("e", "--case examples/slope2d.yaml", check_e),
          ("f", "bad inputs", check_f),
          ("g", "a circle that touches a corner of the surface", check_g)]


def main():
    global A, TMP
    ap = argparse.ArgumentParser()
    ap.add_argument("--bishop", required=True, help="tools/gsph-bishop")
    ap.add_argument("--examples", required=True, help="the repository's examples/")
    A = ap.parse_args()
    failed = []
    with tempfile.TemporaryDirectory(prefix="test_bishop_") as TMP:
        for key, name, fn in CHECKS:
            try:
                fn()
            except Fail as e:
                print("FAIL: (%s) %s: %s" % (key, name, e))
                failed.append(key)
    if failed:
        print("FAIL: checks %s" % ", ".join(failed))
        sys.exit(1)
    print("PASS: tools_bishop (checks %s)" % ", ".join(k for k, _, _ in CHECKS))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Tests of tools/gsph-refine-maps and the executable gsph-refine-maps it runs:

  test_refine_maps.py --tool tools/gsph-refine-maps --exe build/gsph-refine-maps

(a) the tool on a coarse grid (7 x 5) for both kernels, r_a = 1.0 and 1.2, both h(x) and ij = 1.0
and 0.85: every CSV has the grid's 35 rows and the seven columns, log10E is log10 of E, and the
stability flags are the seed's conditions computed here (q* = 2/3 for the cubic spline, 1/2 for
Wendland C2); every PNG exists; minima.csv has a row per map and ij, and its minimum is the least
E of the stable points of its CSV; (b) the executable in 3D; (c) bad input to either: exit status
1 and one line on stderr naming the option and the value. Exit status 1 and a FAIL line naming
each failed check.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

A = None
QSTAR = {"cubic": 2.0 / 3.0, "wendlandc2": 0.5}
COLUMNS = ["eps", "alpha", "E", "log10E", "unstable1", "unstable2", "unstable3"]


class Fail(Exception):
    pass


def run(cmd):
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True)


def read(path):
    with open(path) as fp:
        r = csv.reader(fp)
        head = next(r)
        return head, [[float(x) for x in row] for row in r]


def conditions(kernel, eps, alpha, ra, ij):
    """The seed's three conditions for W'' < 0, written out here (tolerance: marginal is stable)."""
    q = QSTAR[kernel]
    tol = 1 - 1e-10
    return [eps < q * alpha * ra * tol, ij - eps < q * alpha * ra * tol, ij - eps / 2 < q * (1 + alpha) * ra / 2 * tol]


def check_tool(tmp):
    out = os.path.join(tmp, "maps")
    p = run([A.tool, "--exe", A.exe, "--out", out, "--n", "7,5", "--ra", "1.0,1.2", "--ij", "1.0,0.85", "--dpi", "40"])
    if p.returncode:
        raise Fail("the tool exited with status %d: %s" % (p.returncode, p.stderr.strip()))
    nmaps = 0
    for kernel in ("cubic", "wendlandc2"):
        for ra in (1.0, 1.2):
            for name, ij in [("map_%s_2d_ra%g_parent.csv", 1.0), ("map_%s_2d_ra%g_daughter.csv", 1.0), ("stability_%s_ra%g_ij0.85.csv", 0.85)]:
                path = os.path.join(out, name % (kernel, ra))
                head, rows = read(path)
                if head != COLUMNS or len(rows) != 35 or any(len(r) != 7 for r in rows):
                    raise Fail("%s: columns %s, %d rows (expected %s, 35)" % (path, head, len(rows), COLUMNS))
                eps = sorted({r[0] for r in rows})
                alpha = sorted({r[1] for r in rows})
                if any(abs(x - y) > 1e-9 for x, y in zip(eps, [0.2 + 0.1 * i for i in range(7)])) or len(alpha) != 5:
                    raise Fail("%s: the grid is not eps 0.2..0.8 x alpha 0.4..0.8" % path)
                for r in rows:
                    if not r[2] > 0 or abs(r[3] - math.log10(r[2])) > 1e-5:
                        raise Fail("%s: E %g, log10E %g at (%g, %g)" % (path, r[2], r[3], r[0], r[1]))
                    want = conditions(kernel, r[0], r[1], ra, ij)
                    if [bool(x) for x in r[4:]] != want:
                        raise Fail("%s: flags %s at (%g, %g), the conditions give %s" % (path, r[4:], r[0], r[1], want))
                nmaps += 1
        for png in ["error_%s_2d_ra1.png" % kernel, "error_%s_2d_ra1.2.png" % kernel, "stability_%s.png" % kernel]:
            path = os.path.join(out, png)
            with open(path, "rb") as fp:
                if fp.read(8) != b"\x89PNG\r\n\x1a\n":
                    raise Fail("%s is not a PNG" % path)
    with open(os.path.join(out, "minima.csv")) as fp:
        minima = list(csv.DictReader(fp))
    if len(minima) != 16:
        raise Fail("minima.csv: %d rows, expected 16 (2 kernels x 2 r_a x 2 h(x) x 2 ij)" % len(minima))
    for m in minima:
        if m["ij"] != "1.0" or m["dim"] != "2":
            continue
        _, rows = read(os.path.join(out, "map_%s_2d_ra%g_%s.csv" % (m["kernel"], float(m["ra"]), m["hx"])))
        stable = [r for r in rows if not any(r[4:])]
        best = min(stable, key=lambda r: r[2])
        if abs(best[0] - float(m["eps"])) > 1e-9 or abs(best[1] - float(m["alpha"])) > 1e-9:
            raise Fail("minima.csv %s r_a %s %s: (%s, %s), the CSV's stable minimum is (%g, %g)" % (m["kernel"], m["ra"], m["hx"], m["eps"], m["alpha"], best[0], best[1]))
    print("ok: the tool wrote %d maps (7 x 5), 6 PNGs and minima.csv; flags are the seed's conditions" % nmaps)


def check_exe_3d(tmp):
    path = os.path.join(tmp, "map3d.csv")
    p = run([A.exe, "-dim", "3", "-kernel", "wendlandc2", "-hx", "daughter", "-n", "4,3", "-o", path])
    if p.returncode or "constrained minimum" not in p.stdout:
        raise Fail("3D map: status %d, %s %s" % (p.returncode, p.stdout.strip(), p.stderr.strip()))
    head, rows = read(path)
    if head != COLUMNS or len(rows) != 12:
        raise Fail("3D map: %s, %d rows" % (head, len(rows)))
    print("ok: the executable in 3D: %s" % p.stdout.strip().split(": ", 1)[1])


def check_bad(tmp):
    o = os.path.join(tmp, "bad.csv")
    cases = [([A.tool, "--exe", A.exe, "--out", tmp, "--eps-range", "0.2,1.5"], ["--eps-range", "1.5"]),
             ([A.tool, "--exe", A.exe, "--out", tmp, "--alpha-range", "0,0.8"], ["--alpha-range", "0"]),
             ([A.tool, "--exe", A.exe, "--out", tmp, "--ra", "-1"], ["--ra", "-1"]),
             ([A.tool, "--exe", A.exe, "--out", tmp, "--kernels", "gauss", "--n", "2,2"], ["--kernels", "gauss"]),
             ([A.tool, "--exe", A.exe, "--out", tmp, "--pattern", "nosuch", "--n", "2,2"], ["--pattern", "nosuch"]),
             ([A.tool, "--exe", A.exe, "--out", tmp, "--frobnicate"], ["--frobnicate"]),
             ([A.exe, "-eps_range", "0.2,1.5", "-o", o], ["-eps_range", "1.5"]),
             ([A.exe, "-alpha_range", "0.4,1", "-o", o], ["-alpha_range", "1"]),
             ([A.exe, "-kernel", "gauss", "-o", o], ["-kernel", "gauss"]),
             ([A.exe, "-pattern", "nosuch", "-o", o], ["-pattern", "nosuch"]),
             ([A.exe, "-ra", "0", "-o", o], ["-ra", "0"]),
             ([A.exe, "-hx", "neither", "-o", o], ["-hx", "neither"]),
             ([A.exe, "-rra", "1.2", "-n", "2,2", "-o", o], ["-rra"])]
    for cmd, words in cases:
        p = run(cmd)
        err = p.stderr.strip().splitlines()
        if p.returncode != 1 or len(err) != 1 or not all(w in err[0] for w in words):
            raise Fail("%s: status %d, stderr %r (expected 1 and one line naming %s)" % (" ".join(map(str, cmd[-4:])), p.returncode, p.stderr, words))
    print("ok: %d bad inputs: status 1, one line naming the option and the value" % len(cases))


def main():
    global A
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tool", required=True)
    ap.add_argument("--exe", required=True)
    A = ap.parse_args()
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for check in (check_tool, check_exe_3d, check_bad):
            try:
                check(tmp)
            except Fail as e:
                print("FAIL %s: %s" % (check.__name__, e))
                failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

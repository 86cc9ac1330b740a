#!/usr/bin/python3
"""Tests of bench/partition_quality.py (Morton and RCB partition quality for virtual ranks):

  test_partition_quality.py --tool TOOL

Each check compares the tool with facts derived independently of it and prints what it measured:
(a) a uniform cube lattice, P = 8, RCB: imbalance exactly 1 and the same ghost count on every rank
(the octants are mirror images), the ghosts counted by hand; (b) Morton on the same cube, P = 8
(8 cells a side, a power of two: the curve's octants are the cube's), imbalance exactly 1 and the
same hand count; (c) a slab of 16 x 8 x 1 cells, P = 2: each rank owns 8 x 8 cells and its halo is
the 8 cells of the other's first column, halo/owned = 8/64, both rules; (d) bad inputs: exit
status 2 and one line on stderr naming the option. Exit status 1 and a FAIL line per failed check.
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

import numpy as np

A = None
TMP = None
CS_PER_DP = 2.0 * 1.2 * 1.1   # kappa h_factor (1 + skin): the cell size in units of the tool's --dp


class Fail(Exception):
    pass


def run(args, check=True):
    cmd = [A.tool] + [str(a) for a in args]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise Fail("%s exited with status %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p


def table(points, cell, lower, upper, P, part="both"):
    """The tool on the given points (a cell size `cell`), its CSV rows by P."""
    npy, out = os.path.join(TMP, "x.npy"), os.path.join(TMP, "t.csv")
    np.save(npy, points)
    run(["--npy", npy, "--dp", repr(cell / CS_PER_DP), "--domain-lower", ",".join(map(repr, lower)),
         "--domain-upper", ",".join(map(repr, upper)), "--max-ranks", P, "--partition", part, "--csv", out, "--quiet"])
    with open(out) as fp:
        return {int(r["P"]): r for r in csv.DictReader(fp)}


def lattice(n, spacing):
    a = (np.arange(n[0]) + 0.5) * spacing, (np.arange(n[1]) + 0.5) * spacing, (np.arange(n[2]) + 0.5) * spacing
    g = np.meshgrid(*a, indexing="ij")
    return np.stack([v.ravel() for v in g], axis=1)


def octant_ghosts(m, k):
    """Ghosts of one octant of a cube of 2m cells a side, k^3 particles per cell, the octants
    touching across the mid-planes: the other octants' cells within one cell of it, by hand:
    3 face slabs m x m x 1, 3 edge columns m x 1 x 1, 1 corner cell."""
    return (3 * m * m + 3 * m + 1) * k ** 3


def check_a_b():
    m, k = 4, 3                        # 8 cells a side, 3 particles a cell a direction: 24^3 particles
    cell = 0.125
    pts = lattice((2 * m * k,) * 3, cell / k)
    t = table(pts, cell, (0, 0, 0), (1, 1, 1), 8)[8]
    owned = (m * k) ** 3
    g = octant_ghosts(m, k)
    hand = g / owned
    print("(a) cube 24^3, P = 8, RCB: imbalance %s (count %s), halo/owned max %s mean %s, by hand %.6f (%d ghosts / %d owned), neighbours %s"
          % (t["r_imb_work"], t["r_imb_n"], t["r_halo_max"], t["r_halo_mean"], hand, g, owned, t["r_nbrs_max"]))
    print("(b) cube 24^3, P = 8, Morton: imbalance %s (count %s), halo/owned max %s mean %s, SF rule %s, neighbours %s"
          % (t["m_imb_work"], t["m_imb_n"], t["m_halo_max"], t["m_halo_mean"], t["msf_halo_max"], t["m_nbrs_max"]))
    errs = []
    if float(t["r_imb_work"]) != 1.0 or float(t["r_imb_n"]) != 1.0:
        errs.append("(a) RCB imbalance %s / %s, not exactly 1" % (t["r_imb_work"], t["r_imb_n"]))
    # every rank the same ghosts: then the max ratio equals the mean ratio, both the hand count
    if abs(float(t["r_halo_max"]) - float(t["r_halo_mean"])) > 1e-5 or abs(float(t["r_halo_max"]) / hand - 1) > 1e-5:
        errs.append("(a) RCB halo/owned max %s mean %s, by hand %.6f on every rank" % (t["r_halo_max"], t["r_halo_mean"], hand))
    if int(t["r_nbrs_max"]) != 7:
        errs.append("(a) RCB neighbours %s, an octant touches 7" % t["r_nbrs_max"])
    if float(t["m_imb_work"]) != 1.0 or float(t["m_imb_n"]) != 1.0:
        errs.append("(b) Morton imbalance %s / %s, not exactly 1" % (t["m_imb_work"], t["m_imb_n"]))
    for key in ("m_halo_max", "m_halo_mean", "msf_halo_max"):
        if abs(float(t[key]) / hand - 1) > 1e-5:
            errs.append("(b) Morton %s = %s, by hand %.6f" % (key, t[key], hand))
    if errs:
        raise Fail("; ".join(errs))


def check_c():
    k, cell = 3, 0.125
    pts = lattice((16 * k, 8 * k, 1 * k), cell / k)          # 16 x 8 x 1 cells
    t = table(pts, cell, (0, 0, 0), (2, 1, 0.125), 2)[2]
    hand = (8 * k ** 3) / (64 * k ** 3)                      # one column of 8 cells over 8 x 8 cells
    print("(c) slab 16 x 8 x 1 cells, P = 2: Morton halo/owned max %s mean %s (SF rule %s), RCB %s / %s, by hand %.6f; imbalance %s, %s"
          % (t["m_halo_max"], t["m_halo_mean"], t["msf_halo_max"], t["r_halo_max"], t["r_halo_mean"], hand, t["m_imb_work"], t["r_imb_work"]))
    for key in ("m_halo_max", "m_halo_mean", "msf_halo_max", "msf_halo_mean", "r_halo_max", "r_halo_mean"):
        if abs(float(t[key]) / hand - 1) > 1e-5:
            raise Fail("(c) %s = %s, by hand 8/64 = %.6f" % (key, t[key], hand))
    if float(t["m_imb_work"]) != 1.0 or float(t["r_imb_work"]) != 1.0:
        raise Fail("(c) imbalance %s / %s, not 1" % (t["m_imb_work"], t["r_imb_work"]))


def check_d():
    missing = os.path.join(TMP, "no_such.h5")
    for args, opt, val in ((["--n", "500"], "--n", "500"), (["--max-ranks", "1"], "--max-ranks", "1"),
                           (["--h5", missing], "--h5", missing)):
        p = run(args, check=False)
        err = p.stderr.strip()
        print("(d) %s: status %d, stderr %r" % (" ".join(args), p.returncode, err))
        if p.returncode != 2:
            raise Fail("(d) %s: exit status %d, not 2" % (" ".join(args), p.returncode))
        if len(err.splitlines()) != 1 or opt not in err or val not in err:
            raise Fail("(d) %s: stderr %r does not name %s and %s on one line" % (" ".join(args), err, opt, val))


def main():
    global A, TMP
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    A = ap.parse_args()
    failed = 0
    with tempfile.TemporaryDirectory() as d:
        TMP = d
        for name, f in (("a,b", check_a_b), ("c", check_c), ("d", check_d)):
            try:
                f()
            except Fail as e:
                print("FAIL (%s): %s" % (name, e))
                failed += 1
    if failed:
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()

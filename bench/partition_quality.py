#!/usr/bin/python3
"""Partition quality of GSPH's Morton splitter against recursive coordinate bisection, for 2 to
4096 virtual ranks, computed without running them, and a model of the step time built on it.

  bench/partition_quality.py [--n 1e6] [--h5 FILE] [--max-ranks 4096] [--csv F] [--png F] ...

Particles: the 3D soil collapse of examples/soil_collapse3d.yaml (soil block 0.2 x 0.2 x 0.1 m,
floor, back wall and two side walls; domain and h_factor from the YAML) on a lattice of spacing dp
(points at lower + (i + 1/2) dp, as src/case/bodies.cpp places them), dp chosen to give about --n
particles; or the positions of a GSPH HDF5 output (--h5, /particles/position) such as a collapsed
deposit.

Morton partition, as src/partition/partition.cpp builds it: a uniform grid of cells of size
cs = kappa h_max (1 + skin) (kappa = 2, h_max = h_factor dp, skin 0.1 = the -sph_skin default)
from the domain's lower corner; a cell's key interleaves the bits of its indices (x lowest, then
y, then z: SPHCellKey of src/sph/sphimpl.h); each rank owns a contiguous key range. The splitters
are the code's: a histogram of particle work over the top min(3 bits, 20) bits of the key (bins of
2^shift cells), rank r's range starting at the first bin whose preceding work reaches r/P of the
total. Work of a particle: 1, a wall particle 0.25 (ParticleWork of partition.cpp, --wall-work).

RCB partition (for the comparison only): recursive bisection of the particles along the longest
extent of each part's bounding box, cut between particles at half of the part's work (P is a
power of two, so the halves are equal), the ranks of 2P refining those of P.

Halo, one rule for both partitions (cell level): a particle in cell c is a ghost on every other
rank that owns a particle in one of the 3^3 cells around c. It is an upper bound of the particle
level halo (the particles within the support plus skin, cs, of a rank's particles), since cs is
the cell size. For Morton the tool also gives the halo GSPH's SF builds (src/partition/halo.cpp):
a particle goes to the owners of the key ranges of all 27 cells around its cell, empty cells
included ("SF rule", at least the common rule's). Neighbour ranks of a rank: the ranks it sends
ghosts to or receives ghosts from.

Model of a step: T(P) = max_r [ W_r / W N t_pair + G_r t_halo + K_r t_msg ] + t_allreduce log2 P,
W_r the work of rank r (W in all), G_r its ghosts, K_r its neighbour ranks; T(1) = N t_pair;
efficiency E(P) = T(1) / (P T(P)). Where E first falls below 75%, the loss at the critical rank is
split into imbalance (its compute over the mean), halo volume (G_r t_halo) and latency
(K_r t_msg + t_allreduce log2 P), and the largest is named. Not modelled: the Verlet rebuilds'
costs (migration, halo build with two MPI_Alltoall of P integers, list build), amortised over the
steps between rebuilds, and network contention.

numpy only (matplotlib for --png, h5py for --h5). Exit status 2 and one line on stderr for bad input.
"""
import argparse
import math
import os
import sys
import time

import numpy as np

KAPPA = 2.0          # cubic spline support radius / h (src/kernel/kernel.cpp)
SKIN = 0.1           # -sph_skin default (src/sph/sph.cpp)
DOMAIN_LO = (-0.05, -0.05, -0.05)   # examples/soil_collapse3d.yaml
DOMAIN_HI = (0.54, 0.25, 0.20)
H_FACTOR = 1.2
YAML_WALL = 0.03     # the YAML's wall thickness [m]


def bad(opt, val, why):
    sys.stderr.write("partition_quality.py: error: %s %s: %s\n" % (opt, val, why))
    sys.exit(2)


# ---------------------------------------------------------------------------------------------
# Particles
# ---------------------------------------------------------------------------------------------
def soil_boxes(dp, walls):
    """(lower, upper, is_wall) of the bodies of soil_collapse3d.yaml; walls 3 dp thick or the YAML's 0.03 m."""
    t = 3 * dp if walls == "3dp" else YAML_WALL
    return [((0, 0, 0), (0.2, 0.2, 0.1), False),                  # soil
            ((-t, -t, -t), (0.5, 0.2 + t, 0), True),               # floor under the run-out
            ((-t, -t, 0), (0, 0.2 + t, 0.15), True),               # back
            ((0, -t, 0), (0.5, 0, 0.15), True),                    # sides_lo
            ((0, 0.2, 0), (0.5, 0.2 + t, 0.15), True)]             # sides_hi


def box_counts(dp, walls):
    out = []
    for lo, hi, w in soil_boxes(dp, walls):
        n = [max(0, int(round((hi[d] - lo[d]) / dp))) for d in range(3)]
        out.append((lo, n, w))
    return out


def lattice_case(n_target, walls):
    """Positions (N, 3) and wall flags of the soil case at the dp that gives about n_target."""
    dp = 0.005
    for _ in range(60):  # fixed point on the total count (the walls' volume depends on dp with 3dp walls)
        N = sum(np.prod(n) for _, n, _ in box_counts(dp, walls))
        if N == 0:
            dp *= 0.5
            continue
        dp_new = dp * (N / n_target) ** (1.0 / 3.0)
        if abs(dp_new / dp - 1) < 1e-6:
            break
        dp = dp_new
    parts, wall = [], []
    for lo, n, w in box_counts(dp, walls):
        if min(n) == 0:
            continue
        ax = [lo[d] + (np.arange(n[d]) + 0.5) * dp for d in range(3)]
        g = np.meshgrid(*ax, indexing="ij")
        parts.append(np.stack([a.ravel() for a in g], axis=1))
        wall.append(np.full(parts[-1].shape[0], w))
    return np.concatenate(parts), np.concatenate(wall), dp


def read_h5(path, wall_bodies):
    try:
        import h5py
    except ImportError:
        bad("--h5", path, "needs python3-h5py")
    try:
        with h5py.File(path, "r") as f:
            X = np.asarray(f["particles/position"][...], dtype=np.float64)
            h = np.asarray(f["particle_fields/h"][...]).ravel() if "particle_fields/h" in f else None
            body = np.asarray(f["particle_fields/body"][...]).ravel() if "particle_fields/body" in f else None
    except (OSError, KeyError) as e:
        bad("--h5", path, "cannot read particles/position (%s)" % e)
    if X.ndim != 2 or X.shape[1] != 3:
        bad("--h5", path, "particles/position has shape %s, not (N, 3)" % (X.shape,))
    wall = np.isin(body.astype(np.int64), wall_bodies) if body is not None else np.zeros(len(X), bool)
    return X, wall, (float(h.max()) if h is not None and len(h) else None)


# ---------------------------------------------------------------------------------------------
# Cells and Morton keys
# ---------------------------------------------------------------------------------------------
def spread3(v):
    v = v.astype(np.uint64) & np.uint64(0x1fffff)
    for s, m in ((32, 0x1f00000000ffff), (16, 0x1f0000ff0000ff), (8, 0x100f00f00f00f00f),
                 (4, 0x10c30c30c30c30c3), (2, 0x1249249249249249)):
        v = (v | (v << np.uint64(s))) & np.uint64(m)
    return v


def morton(c):
    return spread3(c[..., 0]) | (spread3(c[..., 1]) << np.uint64(1)) | (spread3(c[..., 2]) << np.uint64(2))


class Grid:
    """Occupied cells of the particles, their Morton keys, and each one's 27 neighbours."""

    def __init__(self, X, work, lo, hi, cs):
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        self.nc = np.maximum(1, np.ceil((hi - lo) / cs).astype(np.int64))
        self.bits = int(max(0, math.ceil(math.log2(self.nc.max())))) if self.nc.max() > 1 else 0
        while (1 << self.bits) < self.nc.max():
            self.bits += 1
        c = np.floor((X - lo) / cs).astype(np.int64)
        c = np.clip(c, 0, self.nc - 1)
        nx, ny, nz = self.nc
        lin = c[:, 0] + nx * (c[:, 1] + ny * c[:, 2])
        ucell, inv, cnt = np.unique(lin, return_inverse=True, return_counts=True)
        self.pcell = inv                    # cell (index into the occupied cells) of each particle
        self.M = len(ucell)
        self.count = cnt.astype(np.int64)
        self.work = np.bincount(inv, weights=work, minlength=self.M)
        cc = np.stack([ucell % nx, (ucell // nx) % ny, ucell // (nx * ny)], axis=1)
        self.key = morton(cc)
        dense = np.full(int(nx * ny * nz), -1, dtype=np.int64)
        dense[ucell] = np.arange(self.M)
        off = np.array([(dx, dy, dz) for dz in (-1, 0, 1) for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
        nb = cc[:, None, :] + off[None, :, :]                    # (M, 27, 3)
        inside = np.all((nb >= 0) & (nb < self.nc), axis=2)
        nbc = np.where(inside[..., None], nb, 0)
        nlin = nbc[..., 0] + nx * (nbc[..., 1] + ny * nbc[..., 2])
        self.nbr = np.where(inside, dense[nlin], -1)             # occupied neighbour cells, -1: none
        self.nbkey = morton(nbc)                                 # every in-grid neighbour's key
        self.nbin = inside


def morton_splitters(grid, P, hist_bits=20):
    """GSPH's splitters (SPHPartitionRebalance_Private): first bin whose preceding work reaches r/P."""
    totbits = 3 * grid.bits
    hbits = min(totbits, hist_bits)
    shift = np.uint64(totbits - hbits)
    nbins = 1 << hbits
    hist = np.bincount((grid.key >> shift).astype(np.int64), weights=grid.work, minlength=nbins)
    wsum = hist.sum()
    cumex = np.cumsum(hist) - hist                     # work before bin b
    r = np.arange(1, P, dtype=np.float64)
    b = np.searchsorted(cumex * P, r * wsum, side="left")
    split = np.empty(P + 1, dtype=np.uint64)
    split[0] = 0
    split[P] = np.uint64(0xFFFFFFFFFFFFFFFF)
    split[1:P] = np.where(b < nbins, b.astype(np.uint64) << shift, np.uint64(0xFFFFFFFFFFFFFFFE))
    return split


def key_owner(split, keys):
    return (np.searchsorted(split, keys, side="right") - 1).astype(np.int64)


# ---------------------------------------------------------------------------------------------
# RCB
# ---------------------------------------------------------------------------------------------
def rcb_labels(X, work, levels):
    """Rank of each particle at 2^levels parts; the rank at 2^k is this >> (levels - k)."""
    lab = np.zeros(len(X), dtype=np.int64)

    def rec(idx, level, base):
        if level == levels or len(idx) == 0:
            lab[idx] = base
            return
        Y = X[idx]
        ext = Y.max(axis=0) - Y.min(axis=0)
        d = int(np.argmax(ext))
        o = np.argsort(Y[:, d], kind="stable")
        pre = np.concatenate(([0.0], np.cumsum(work[idx][o])))   # work of the first k particles
        half = 0.5 * pre[-1]
        k = int(np.searchsorted(pre, half, side="left"))          # pre[k] >= half
        if k > 0 and half - pre[k - 1] < pre[k] - half:
            k -= 1                                                # the nearer cut
        rem = levels - level - 1
        rec(idx[o[:k]], level + 1, base)
        rec(idx[o[k:]], level + 1, base + (1 << rem))

    sys.setrecursionlimit(10000)
    rec(np.arange(len(X)), 0, 0)
    return lab


# ---------------------------------------------------------------------------------------------
# Halo
# ---------------------------------------------------------------------------------------------
def halo_fragments(grid, frag_cell, frag_rank, frag_cnt, P, chunk=1 << 17):
    """Ghosts and neighbour ranks per rank, common cell rule. Fragments: (cell, rank, particles),
    sorted by cell then rank. A fragment's particles go to every other rank holding a fragment in
    one of the 27 cells around its cell."""
    F = len(frag_cell)
    start = np.searchsorted(frag_cell, np.arange(grid.M + 1), side="left")
    nfrag = np.diff(start)
    ghosts = np.zeros(P, dtype=np.int64)
    peer = np.zeros(P * P, dtype=bool)
    for f0 in range(0, F, chunk):
        f = np.arange(f0, min(F, f0 + chunk))
        nbc = grid.nbr[frag_cell[f]]                     # (n, 27)
        fi = np.repeat(f, 27)
        nc = nbc.ravel()
        ok = nc >= 0
        fi, nc = fi[ok], nc[ok]
        L = nfrag[nc]
        tot = int(L.sum())
        rf = np.repeat(fi, L)
        first = np.repeat(start[nc], L)
        offs = np.arange(tot) - np.repeat(np.cumsum(L) - L, L)
        dst = frag_rank[first + offs]
        m = dst != frag_rank[rf]
        pk = np.unique(rf[m] * P + dst[m])
        pf, pd = pk // P, pk % P
        ghosts += np.bincount(pd, weights=frag_cnt[pf], minlength=P).astype(np.int64)
        peer[frag_rank[pf] * P + pd] = True
    peer = peer.reshape(P, P)
    nbrs = (peer | peer.T).sum(axis=1)
    return ghosts, nbrs


def halo_sf_rule(grid, owner, P):
    """Morton ghosts as GSPH's SF builds them: to the owners of all 27 cells' key ranges."""
    own_nb = np.where(grid.nbin, owner(grid.nbkey), -1)       # (M, 27)
    s = np.sort(own_nb, axis=1)
    keep = np.ones_like(s, dtype=bool)
    keep[:, 1:] = s[:, 1:] != s[:, :-1]
    src = grid.cell_owner
    keep &= (s >= 0) & (s != src[:, None])
    rows = np.nonzero(keep)
    dst = s[rows]
    ghosts = np.bincount(dst, weights=grid.count[rows[0]], minlength=P).astype(np.int64)
    peer = np.zeros(P * P, dtype=bool)
    peer[src[rows[0]] * P + dst] = True
    peer = peer.reshape(P, P)
    return ghosts, (peer | peer.T).sum(axis=1)


def stats(P, owned, work, ghosts, nbrs):
    mo = owned > 0
    ratio = np.where(mo, ghosts / np.maximum(owned, 1), 0.0)
    return dict(imb_work=work.max() / work.mean(), imb_n=owned.max() / owned.mean(),
                halo_max=ratio.max(), halo_mean=ghosts.sum() / owned.sum(),
                nbrs_max=int(nbrs.max()), nbrs_mean=float(nbrs.mean()),
                empty=int((~mo).sum()))


def model(P, N, work, ghosts, nbrs, a):
    comp = work / work.sum() * N * a.t_pair
    tr = comp + ghosts * a.t_halo + nbrs * a.t_msg
    lat = a.t_allreduce * math.log2(P) if P > 1 else 0.0
    r = int(np.argmax(tr))
    T = tr[r] + lat
    E = N * a.t_pair / (P * T)
    loss = {"imbalance": comp[r] - N * a.t_pair / P, "halo volume": ghosts[r] * a.t_halo,
            "latency": nbrs[r] * a.t_msg + lat}
    return T, E, max(loss, key=loss.get), loss


def loss_terms(pre, loss):
    return {pre + "_loss_imbalance": loss["imbalance"], pre + "_loss_halo": loss["halo volume"],
            pre + "_loss_latency": loss["latency"]}


# ---------------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1].split("\n\n", 1)[1])
    ap.add_argument("--n", default="1e6", help="number of particles of the soil case [-] (default 1e6; at least 1000); ignored with --h5")
    ap.add_argument("--h5", help="GSPH HDF5 output to analyse instead (particles/position, N x 3 [m]; particle_fields/h for h_max if there)")
    ap.add_argument("--npy", help="positions to analyse instead, a numpy .npy file of shape (N, 3) [m] (all work 1)")
    ap.add_argument("--domain-lower", help="x,y,z lower corner of the cell grid [m] (default the YAML's -0.05,-0.05,-0.05, widened to the particles)")
    ap.add_argument("--domain-upper", help="x,y,z upper corner [m] (default the YAML's 0.54,0.25,0.20, widened to the particles)")
    ap.add_argument("--walls", choices=("3dp", "yaml"), default="3dp", help="wall thickness: 3 layers of dp (default) or the YAML's 0.03 m")
    ap.add_argument("--dp", type=float, default=0.005, help="with --h5 (no particle_fields/h) or --npy: h_max = h_factor dp [m] (default 0.005, the YAML's)")
    ap.add_argument("--h-factor", type=float, default=H_FACTOR, help="h / dp [-] (default 1.2, the YAML's)")
    ap.add_argument("--wall-bodies", default="1,2,3,4", help="with --h5: body indices of the walls (default 1,2,3,4: the YAML's floor, back, sides)")
    ap.add_argument("--wall-work", type=float, default=0.25, help="work of a wall particle for the splitters and the model, relative to a soil particle [-] (default 0.25, partition.cpp's)")
    ap.add_argument("--max-ranks", type=int, default=4096, help="largest rank count P [-]; P = 2, 4, 8, ... up to it (default 4096)")
    ap.add_argument("--hist-bits", type=int, default=20, help="bits of the splitters' key histogram (default 20, partition.cpp's)")
    ap.add_argument("--partition", choices=("both", "morton", "rcb"), default="both", help="which partitions to compute (default both)")
    ap.add_argument("--rate", type=float, default=1.0e6, help="measured particle-steps per second of one core (default 1.0e6: the 3D soil collapse, doc/performance.md); t_pair = 1/rate [s]")
    ap.add_argument("--t-halo", type=float, default=5e-8, help="cost per ghost per step [s] (default 5e-8: per velocity-Verlet step two state records of 23 doubles and one gradient of 9, 440 B, at ~10 GB/s, plus packing)")
    ap.add_argument("--t-msg", type=float, default=5e-6, help="latency per neighbour rank per step [s] (default 5e-6: three exchanges a step, ~1.5 us each)")
    ap.add_argument("--t-allreduce", type=float, default=5e-6, help="allreduce cost per log2(P) per step [s] (default 5e-6)")
    ap.add_argument("--csv", help="write the table as CSV to FILE")
    ap.add_argument("--png", help="plot efficiency and halo/owned against P to FILE (needs matplotlib)")
    ap.add_argument("--quiet", action="store_true", help="only the table and the conclusions")
    a = ap.parse_args()

    try:
        n_target = float(a.n)
    except ValueError:
        bad("--n", a.n, "not a number")
    if not (a.h5 or a.npy) and (not math.isfinite(n_target) or n_target < 1000):
        bad("--n", a.n, "needs at least 1000 particles")
    if a.max_ranks < 2:
        bad("--max-ranks", a.max_ranks, "needs at least 2 ranks")
    if a.h5 and not os.path.isfile(a.h5):
        bad("--h5", a.h5, "no such file")
    if a.npy and not os.path.isfile(a.npy):
        bad("--npy", a.npy, "no such file")
    if a.h5 and a.npy:
        bad("--npy", a.npy, "give --h5 or --npy, not both")
    corners = []
    for opt, v in (("--domain-lower", a.domain_lower), ("--domain-upper", a.domain_upper)):
        if v is None:
            corners.append(None)
            continue
        try:
            c = [float(t) for t in v.split(",")]
        except ValueError:
            c = []
        if len(c) != 3 or not all(math.isfinite(t) for t in c):
            bad(opt, v, "needs three numbers x,y,z")
        corners.append(np.array(c))
    if corners[0] is not None and corners[1] is not None and np.any(corners[1] <= corners[0]):
        bad("--domain-upper", a.domain_upper, "must exceed --domain-lower in x, y and z")
    for opt, v in (("--rate", a.rate), ("--dp", a.dp), ("--h-factor", a.h_factor)):
        if not (v > 0 and math.isfinite(v)):
            bad(opt, v, "must be positive")
    for opt, v in (("--t-halo", a.t_halo), ("--t-msg", a.t_msg), ("--t-allreduce", a.t_allreduce), ("--wall-work", a.wall_work)):
        if not (v >= 0 and math.isfinite(v)):
            bad(opt, v, "must be >= 0")
    if not 1 <= a.hist_bits <= 62:
        bad("--hist-bits", a.hist_bits, "must be in 1..62")
    try:
        wall_bodies = [int(s) for s in a.wall_bodies.split(",") if s.strip()]
    except ValueError:
        bad("--wall-bodies", a.wall_bodies, "not a list of integers")
    a.t_pair = 1.0 / a.rate
    say = (lambda *s: None) if a.quiet else (lambda *s: print(*s, flush=True))

    t0 = time.time()
    if a.h5 or a.npy:
        if a.h5:
            X, wall, hmax = read_h5(a.h5, wall_bodies)
        else:
            try:
                X = np.asarray(np.load(a.npy), dtype=np.float64)
            except (OSError, ValueError) as e:
                bad("--npy", a.npy, "cannot read (%s)" % e)
            if X.ndim != 2 or X.shape[1] != 3 or len(X) == 0:
                bad("--npy", a.npy, "holds shape %s, not (N, 3)" % (X.shape,))
            wall, hmax = np.zeros(len(X), bool), None
        if hmax is None:
            hmax = a.h_factor * a.dp
        lo = np.minimum(np.array(DOMAIN_LO) if corners[0] is None else corners[0], X.min(axis=0))
        hi = np.maximum(np.array(DOMAIN_HI) if corners[1] is None else corners[1], X.max(axis=0))
        src = a.h5 or a.npy
    else:
        X, wall, dp = lattice_case(n_target, a.walls)
        hmax = a.h_factor * dp
        lo = np.array(DOMAIN_LO) if corners[0] is None else np.minimum(corners[0], X.min(axis=0))
        hi = np.array(DOMAIN_HI) if corners[1] is None else np.maximum(corners[1], X.max(axis=0))
        src = "soil_collapse3d (lattice, dp = %.4g m, walls %s)" % (dp, "3 dp" if a.walls == "3dp" else "0.03 m")
    N = len(X)
    work = np.where(wall, a.wall_work, 1.0)
    if work.sum() <= 0:
        bad("--wall-work", a.wall_work, "leaves no work")
    cs = KAPPA * hmax * (1 + SKIN)
    grid = Grid(X, work, lo, hi, cs)
    say("# %s: N = %d (%d wall), h_max = %.4g m, cell %.4g m, grid %s (%d bits), %d occupied cells, %.1f particles/cell; %.1f s"
        % (src, N, int(wall.sum()), hmax, cs, "x".join(str(v) for v in grid.nc), grid.bits, grid.M, N / grid.M, time.time() - t0))

    Ps = []
    p = 2
    while p <= a.max_ranks:
        Ps.append(p)
        p *= 2
    levels = int(round(math.log2(Ps[-1])))
    do_m, do_r = a.partition in ("both", "morton"), a.partition in ("both", "rcb")
    if do_r:
        t1 = time.time()
        lab = rcb_labels(X, work, levels)
        say("# RCB to %d parts: %.1f s" % (Ps[-1], time.time() - t1))

    rows = []
    for P in Ps:
        row = {"P": P}
        if do_m:
            split = morton_splitters(grid, P, a.hist_bits)
            co = key_owner(split, grid.key)
            grid.cell_owner = co
            owned = np.bincount(co, weights=grid.count, minlength=P).astype(np.int64)
            wk = np.bincount(co, weights=grid.work, minlength=P)
            g, k = halo_fragments(grid, np.arange(grid.M), co, grid.count, P)
            s = stats(P, owned, wk, g, k)
            T, E, dom, lo_m = model(P, N, wk, g, k, a)
            gs, ks = halo_sf_rule(grid, lambda keys: key_owner(split, keys), P)
            ss = stats(P, owned, wk, gs, ks)
            Ts, Es, doms, lo_s = model(P, N, wk, gs, ks, a)
            row.update({"m_" + kk: v for kk, v in s.items()})
            row.update(m_E=E, m_T=T, m_dom=dom, msf_halo_max=ss["halo_max"], msf_halo_mean=ss["halo_mean"],
                       msf_nbrs_max=ss["nbrs_max"], msf_E=Es, msf_T=Ts, msf_dom=doms)
            row.update(loss_terms("m", lo_m))
            row.update(loss_terms("msf", lo_s))
        if do_r:
            rl = lab >> (levels - int(round(math.log2(P))))
            ck = np.unique(grid.pcell.astype(np.int64) * P + rl, return_counts=True)
            fc, fr = ck[0] // P, ck[0] % P
            owned = np.bincount(rl, minlength=P).astype(np.int64)
            wk = np.bincount(rl, weights=work, minlength=P)
            g, k = halo_fragments(grid, fc, fr, ck[1].astype(np.int64), P)
            s = stats(P, owned, wk, g, k)
            T, E, dom, lo_r = model(P, N, wk, g, k, a)
            row.update({"r_" + kk: v for kk, v in s.items()})
            row.update(r_E=E, r_T=T, r_dom=dom)
            row.update(loss_terms("r", lo_r))
        rows.append(row)
        say("# P = %d done, %.1f s" % (P, time.time() - t0))

    hdr = ("%6s | %8s %8s %7s %7s %5s %7s | %8s %7s %7s %5s | %6s %6s %6s"
           % ("P", "M imb", "M imb_n", "M h/o", "M h/o", "M nbr", "SF h/o", "R imb", "R h/o", "R h/o", "R nbr", "E M", "E M-SF", "E RCB"))
    print(hdr)
    print("%6s | %8s %8s %7s %7s %5s %7s | %8s %7s %7s %5s | %6s %6s %6s"
          % ("", "work", "count", "max", "mean", "max", "max", "work", "max", "mean", "max", "", "", ""))
    for r in rows:
        f = lambda k, fmt: (fmt % r[k]) if k in r else "-"
        print("%6d | %8s %8s %7s %7s %5s %7s | %8s %7s %7s %5s | %6s %6s %6s"
              % (r["P"], f("m_imb_work", "%.4f"), f("m_imb_n", "%.4f"), f("m_halo_max", "%.3f"), f("m_halo_mean", "%.3f"),
                 f("m_nbrs_max", "%d"), f("msf_halo_max", "%.3f"), f("r_imb_work", "%.4f"), f("r_halo_max", "%.3f"),
                 f("r_halo_mean", "%.3f"), f("r_nbrs_max", "%d"), f("m_E", "%.3f"),
                 f("msf_E", "%.3f"), f("r_E", "%.3f")))
    for name, pre in (("Morton", "m"), ("Morton, SF rule", "msf"), ("RCB", "r")):
        ek, dk = pre + "_E", pre + "_dom"
        if ek not in rows[0]:
            continue
        below = [r for r in rows if r[ek] < 0.75]
        if below:
            r = below[0]
            print("%s: efficiency first below 75%% at P = %d (E = %.3f), dominant loss: %s (step %.3g ms, ideal %.3g ms; "
                  "critical rank's losses: imbalance %.3g ms, halo volume %.3g ms, latency %.3g ms)"
                  % (name, r["P"], r[ek], r[dk], 1e3 * r[pre + "_T"], 1e3 * N * a.t_pair / r["P"],
                     1e3 * r[pre + "_loss_imbalance"], 1e3 * r[pre + "_loss_halo"], 1e3 * r[pre + "_loss_latency"]))
        else:
            print("%s: efficiency stays at or above 75%% up to P = %d (E = %.3f)" % (name, rows[-1]["P"], rows[-1][ek]))
    print("# model: t_pair %.3g s, t_halo %.3g s/ghost, t_msg %.3g s/neighbour, t_allreduce %.3g s x log2 P; wall work %.3g; %.1f s in all"
          % (a.t_pair, a.t_halo, a.t_msg, a.t_allreduce, a.wall_work, time.time() - t0))

    if a.csv:
        keys = list(rows[0].keys())
        with open(a.csv, "w") as fp:
            fp.write(",".join(keys) + "\n")
            for r in rows:
                fp.write(",".join(("%.6g" % r[k]) if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n")
    if a.png:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            bad("--png", a.png, "needs matplotlib")
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        P = [r["P"] for r in rows]
        for k, lab_, st in (("m_E", "Morton", "o-"), ("msf_E", "Morton (SF rule)", "s--"), ("r_E", "RCB", "^-")):
            if k in rows[0]:
                ax[0].plot(P, [r[k] for r in rows], st, label=lab_)
        ax[0].axhline(0.75, color="k", lw=0.5)
        ax[0].set_ylabel("modelled parallel efficiency")
        for k, lab_, st in (("m_halo_max", "Morton max", "o-"), ("m_halo_mean", "Morton mean", "o:"),
                            ("r_halo_max", "RCB max", "^-"), ("r_halo_mean", "RCB mean", "^:")):
            if k in rows[0]:
                ax[1].plot(P, [r[k] for r in rows], st, label=lab_)
        ax[1].set_ylabel("halo / owned")
        ax[1].set_yscale("log")
        for x in ax:
            x.set_xscale("log", base=2)
            x.set_xlabel("ranks P")
            x.legend()
            x.grid(True, which="both", lw=0.3)
        fig.suptitle("%s, N = %d" % (src, N), fontsize=9)
        fig.tight_layout()
        fig.savefig(a.png, dpi=120)


if __name__ == "__main__":
    main()

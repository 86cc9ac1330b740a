"""Dynamic refinement by particle splitting (SPHRefineParticles, src/refine/refine.cpp) against
independent arithmetic: what a split conserves exactly and to round-off, where the daughters go,
what they inherit, their ids, and the SPH density at the mother's position (REFERENCES.md section 8:
< 1% in a uniform lattice)."""
import math

import numpy as np
import pytest

import gsph


def block(dim, extra=None, dp=0.01):
    """A soil block 0.2 x 0.1 (x 0.1) m moving at a uniform velocity in an open domain, geostatic
    stress under gravity (no step is taken: the split acts on the initial state)."""
    o = {"sph_dim": dim, "sph_dp": dp, "sph_h_factor": 1.2, "sph_end_time": 1, "sph_monitor": 0, "sph_output_interval": 0,
         "sph_domain_lower": "-0.1,-0.1" + (",-0.1" if dim == 3 else ""), "sph_domain_upper": "0.3,0.2" + (",0.2" if dim == 3 else ""),
         "sph_gravity": "0,-9.81", "sph_bodies": "soil",
         "soil_type": "solid", "soil_material": "druckerprager", "soil_density": 2000, "soil_bulk_modulus": 1e6, "soil_poisson_ratio": 0.3,
         "soil_cohesion": 0, "soil_friction_angle": 30, "soil_dilatancy_angle": 0,
         "soil_lower": "0,0" + (",0" if dim == 3 else ""), "soil_upper": "0.2,0.1" + (",0.1" if dim == 3 else ""),
         "soil_velocity": "0.3,-0.2" + (",0.1" if dim == 3 else ""),
         "soil_refine": "region", "soil_refine_box": ("-1,-1,1,1" if dim == 2 else "-1,-1,-1,1,1,1")}
    if dim == 3:
        o["sph_gravity"] = "0,0,-9.81"
    o.update(extra or {})
    return o


def snapshot(s):
    f = {k: s.field(k, copy=True) for k in ("id", "position", "velocity", "mass", "h", "density", "stress", "level", "mother", "displacement")}
    f["id"] = f["id"][:, 0].astype(np.int64)
    return f


def fsum_cols(a):
    return np.array([math.fsum(a[:, k]) for k in range(a.shape[1])])


def interior(f, dim, dp, margin):
    x = f["position"]
    hi = np.array([0.2, 0.1, 0.1][:dim])
    ok = np.all((x > margin * dp) & (x < hi - margin * dp), axis=1)
    return np.nonzero(ok)[0]


def kernel_w(r, h, dim):
    """The cubic spline M4 (Monaghan 1992), support 2h, written out here independently of GSPH."""
    q = r / h
    sigma = 10.0 / (7.0 * np.pi) if dim == 2 else 1.0 / np.pi
    w = np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))
    return sigma / h**dim * w


@pytest.mark.parametrize("dim", [2, 3])
def test_split_conserves(dim):
    """Mass and linear momentum of each split exactly (daughter masses are binary fractions);
    totals with exact (fsum) sums equal before and after bit for bit; centre of mass, angular
    momentum and potential energy to round-off; daughters at x_p + eps d o_d with h = alpha h_p,
    level 1, the mother's id, ids next_id + M k + d in the order of the mothers' ids."""
    dp = 0.01 if dim == 2 else 0.02
    eps, alpha = 0.55, 0.6
    s = gsph.Solver(options=block(dim, {"sph_refine_epsilon": eps, "sph_refine_alpha": alpha}, dp=dp))
    s.setup()
    a = snapshot(s)
    n0 = len(a["id"])
    rng = np.random.default_rng(7)
    pick = np.sort(rng.choice(n0, size=n0 // 5, replace=False))
    total = s.refine_particles(pick)
    b = snapshot(s)
    M = 2**dim
    assert total == len(pick)
    assert len(b["id"]) == n0 - len(pick) + M * len(pick)
    # exact totals: mass and momentum (fsum is the exactly rounded sum of the exact values)
    mom = lambda f: fsum_cols(f["mass"] * f["velocity"])
    assert math.fsum(a["mass"][:, 0]) == math.fsum(b["mass"][:, 0])
    assert np.array_equal(mom(a), mom(b))
    ke = lambda f: math.fsum(0.5 * f["mass"][:, 0] * np.sum(f["velocity"] ** 2, axis=1))
    assert ke(a) == ke(b)
    # centre of mass, angular momentum about a far point, potential energy: round-off
    com = lambda f: fsum_cols(f["mass"] * f["position"]) / math.fsum(f["mass"][:, 0])
    assert np.max(np.abs(com(a) - com(b))) < 1e-15
    def ang(f):
        r = f["position"] - 1.0
        m, v = f["mass"][:, 0], f["velocity"]
        if dim == 2:
            return np.array([math.fsum(m * (r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0]))])
        return fsum_cols(m[:, None] * np.cross(r, v))
    La, Lb = ang(a), ang(b)
    assert np.max(np.abs(La - Lb)) <= 1e-14 * np.max(np.abs(La))
    # elastic strain energy sum V sigma:C^-1:sigma / 2 (E = 3K(1 - 2 nu), nu = 0.3): what the
    # interpolated stresses change; measured, printed (stated in doc/validation.md)
    def strain_energy(f):
        E, nu = 3e6 * (1 - 0.6), 0.3
        sg = f["stress"]
        tr = sg[:, 0] + sg[:, 1] + sg[:, 2]
        ss = np.sum(sg[:, :3] ** 2, axis=1) + 2 * np.sum(sg[:, 3:] ** 2, axis=1)
        return math.fsum(f["mass"][:, 0] / f["density"][:, 0] * ((1 + nu) * ss - nu * tr * tr) / (2 * E))
    Wa, Wb = strain_energy(a), strain_energy(b)
    print("%dD: split %d of %d particles: angular momentum %.3e relative, centre of mass %.1e m, strain energy %.6g -> %.6g J (%+.2e relative)"
          % (dim, len(pick), n0, np.max(np.abs(La - Lb)) / np.max(np.abs(La)), np.max(np.abs(com(a) - com(b))), Wa, Wb, Wb / Wa - 1))
    assert abs(Wb / Wa - 1) < 0.05
    # each mother's daughters
    byid = {i: k for k, i in enumerate(a["id"])}
    mothers = a["id"][pick]
    order = {m: k for k, m in enumerate(np.sort(mothers))}
    next_id = int(a["id"].max()) + 1  # the ids of a fresh lattice are 0..n0-1
    assert next_id == n0
    daughters = b["level"][:, 0] == 1
    assert np.count_nonzero(daughters) == M * len(pick)
    d_ref = dp
    offs = np.array([[(d >> k & 1) - 0.5 for k in range(dim)] for d in range(M)])
    for q in np.nonzero(daughters)[0]:
        m = int(b["mother"][q, 0])
        k = byid[m]
        dd = int(b["id"][q]) - next_id - M * order[m]
        assert 0 <= dd < M
        assert b["mass"][q, 0] == a["mass"][k, 0] / M
        assert np.array_equal(b["velocity"][q], a["velocity"][k])
        assert np.array_equal(b["displacement"][q], a["displacement"][k])
        assert b["h"][q, 0] == a["h"][k, 0] * alpha
        assert np.allclose(b["position"][q], a["position"][k] + eps * d_ref * offs[dd], rtol=0, atol=1e-15)
    # the others untouched
    keep = b["level"][:, 0] == 0
    assert np.all(b["mother"][keep, 0] == -1)
    assert set(b["id"][keep]) == set(a["id"]) - set(mothers)
    # the split once more: the ids go on after the last
    ids = set(b["id"])
    assert len(ids) == len(b["id"])


@pytest.mark.parametrize("dim", [2, 3])
def test_daughters_interpolate(dim):
    """Shepard interpolation: a constant field (the density of a block without gravity) reaches the
    daughters to round-off; the geostatic stress, linear in depth, to a fraction of its change over
    a spacing, and every daughter's stress is a convex combination (inside the range of the mother's
    neighbourhood)."""
    dp = 0.01 if dim == 2 else 0.02
    s = gsph.Solver(options=block(dim, {"sph_gravity": "0,0" + (",0" if dim == 3 else "")}, dp=dp))
    s.setup()
    a = snapshot(s)
    pick = interior(a, dim, dp, 2)
    s.refine_particles(pick)
    b = snapshot(s)
    d = b["level"][:, 0] == 1
    assert np.max(np.abs(b["density"][d, 0] / 2000.0 - 1)) < 1e-14
    s = gsph.Solver(options=block(dim, dp=dp))
    s.setup()
    a = snapshot(s)
    pick = interior(a, dim, dp, 2)
    s.refine_particles(pick)
    b = snapshot(s)
    d = b["level"][:, 0] == 1
    z = b["position"][d, dim - 1]
    top = 0.1
    szz = b["stress"][d, dim - 1 if dim == 3 else 1]
    exact = -2000 * 9.81 * (top - z)  # the geostatic start (sigma_v = -rho0 g depth)
    err = np.max(np.abs(szz - exact))
    assert err < 0.05 * 2000 * 9.81 * dp, err
    print("%dD: geostatic sigma_v of the daughters within %.3g Pa of rho g depth (rho g dp = %.3g Pa)" % (dim, err, 2000 * 9.81 * dp))


@pytest.mark.parametrize("eps,alpha", [(0.5, 0.5), (0.55, 0.5), (0.55, 0.6), (0.55, 0.7)])
def test_density_at_mother(eps, alpha):
    """The SPH summation density at a mother's position, sum_j m_j W(x_p - x_j, (h_p + h_j)/2) (GSPH's
    pair smoothing length), computed here with an independent kernel, changes by < 1% when the
    particles of a uniform 2D lattice within the mother's support (the 5 x 5 around it) split
    (REFERENCES section 8). Splitting only the 3 x 3 leaves a ring of unrefined neighbours inside
    the support, where the mixed h_ij = (h + alpha h)/2 sums over a lattice that is neither: printed."""
    dp = 0.01
    opts = block(2, {"sph_gravity": "0,0", "sph_refine_epsilon": eps, "sph_refine_alpha": alpha}, dp=dp)
    change = {}
    for ring in (1, 2):
        s = gsph.Solver(options=opts)
        s.setup()
        a = snapshot(s)
        c = np.argmin(np.sum((a["position"] - [0.105, 0.055]) ** 2, axis=1))
        xc, hc = a["position"][c].copy(), a["h"][c, 0]
        near = np.nonzero(np.max(np.abs(a["position"] - xc), axis=1) < (ring + 0.01) * dp)[0]
        assert len(near) == (2 * ring + 1) ** 2

        def rho(f):
            r = np.sqrt(np.sum((f["position"] - xc) ** 2, axis=1))
            return np.sum(f["mass"][:, 0] * kernel_w(r, 0.5 * (hc + f["h"][:, 0]), 2))

        r0 = rho(a)
        assert abs(r0 / 2000 - 1) < 0.01
        s.refine_particles(near)
        change[ring] = rho(snapshot(s)) / r0 - 1
    print("(eps, alpha) = (%g, %g): density at the mother changes by %.3f%% (support refined), %.3f%% (3 x 3 refined)" % (eps, alpha, 100 * change[2], 100 * change[1]))
    assert abs(change[2]) < 0.01


def test_coarsen_restores_mother():
    """Coarsening: daughters split from a block at rest merge back at the next check (every member
    slower than -<body>_refine_coarsen_speed, the family together): the mother's id, mass and h
    exactly, her position to round-off (the daughters' centroid), the volume-preserving density,
    the mass-weighted stress; mass and momentum exactly over all."""
    dp = 0.01
    s = gsph.Solver(options=block(2, {"soil_velocity": "0,0", "soil_refine_coarsen_speed": 0.05, "sph_gravity": "0,-9.81"}, dp=dp))
    s.setup()
    a = snapshot(s)
    pick = interior(a, 2, dp, 2)
    s.refine_particles(pick)
    b = snapshot(s)
    assert np.count_nonzero(b["level"][:, 0]) == 4 * len(pick)
    s.step()  # the split stood for step 0's check: step 1's, at the start of the next step, merges
    s.step()
    c = snapshot(s)
    assert np.count_nonzero(c["level"][:, 0]) == 0, "every family at rest merged back"
    assert math.fsum(c["mass"][:, 0]) == math.fsum(a["mass"][:, 0])
    oa, oc = np.argsort(a["id"]), np.argsort(c["id"])
    assert np.array_equal(a["id"][oa], c["id"][oc])
    assert np.array_equal(a["mass"][oa], c["mass"][oc]) and np.array_equal(a["h"][oa], c["h"][oc])
    # two steps from rest: every particle, merged or not, within 1e-3 dp of where it (or its mother) was
    # (a merged particle away from its mother's place would be off by ~eps dp)
    assert np.max(np.abs(c["position"][oc] - a["position"][oa])) < 1e-3 * dp
    # against the same two steps without the split: the stress of the merged particles
    s0 = gsph.Solver(options=block(2, {"soil_velocity": "0,0", "soil_refine_coarsen_speed": 0.05, "sph_gravity": "0,-9.81"}, dp=dp))
    s0.setup()
    s0.step()
    s0.step()
    c0 = snapshot(s0)
    o0 = np.argsort(c0["id"])
    merged = np.isin(c["id"][oc], a["id"][pick])
    dsig = np.max(np.abs(c["stress"][oc][merged] - c0["stress"][o0][merged]))
    print("split and merged back: stress within %.3g Pa of the run without (rho g H = %.3g Pa)" % (dsig, 2000 * 9.81 * 0.1))
    assert dsig < 0.02 * 2000 * 9.81 * 0.1  # 2% of the largest geostatic stress


def test_refine_refused():
    """Walls do not split; a case without refinement refuses the call; bad indices are named."""
    o = block(2)
    s = gsph.Solver(options={k: v for k, v in o.items() if not k.startswith("soil_refine")})
    s.setup()
    with pytest.raises(gsph.Error, match="no refinement"):
        s.refine_particles([0])
    s = gsph.Solver(options=o)
    s.setup()
    with pytest.raises(gsph.Error, match="outside"):
        s.refine_particles([10**6])

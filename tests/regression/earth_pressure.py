"""Closed-form and limit-equilibrium references of soil-structure interaction for the tests.

McKyes's (1985) planar wedge of the fundamental earth-moving equation (Reece 1964), in plane strain
and with McKyes and Ali's (1977) side crescents for a narrow blade; Coulomb's and Terzaghi's
log-spiral passive earth pressure coefficients for a vertical wall and a level surface, c = 0.
Angles in radians. Nothing here reads GSPH's output: these are the independent side of the checks.
"""
import math

import numpy as np


def mckyes_n_gamma(alpha, delta, phi, d=1.0, w=None):
    """N_gamma of P = gamma d^2 w N_gamma (c = 0, no surcharge) for a blade at rake alpha with an
    interface friction angle delta cutting at depth d, and the failure plane's angle beta from the
    horizontal that minimises it. In plane strain (w None, P per metre):
      N_gamma = min over beta of (r / 2d) / [cos(alpha + delta) + sin(alpha + delta) cot(beta + phi)],
      r = d (cot alpha + cot beta)
    (the wedge ahead of the blade reaches the surface r ahead of the face's top). For a blade of
    width w McKyes and Ali add two side crescents of radius r, each spanning rho on its side,
    cos rho = d cot alpha / r, whose elementary wedges push along their own directions:
      N_gamma = min over beta of (r / 2d) [1 + (2 r / 3 w) sin rho] / [same denominator].
    Returns (N_gamma, beta, r, rho)."""
    beta = np.radians(np.arange(0.5, 90 - math.degrees(phi), 0.01))
    cota = 1 / math.tan(alpha)
    r = d * (cota + 1 / np.tan(beta))
    rho = np.arccos(np.clip(d * cota / r, -1, 1))
    side = 0 if w is None else 2 * r / (3 * w) * np.sin(rho)
    n = r / (2 * d) * (1 + side) / (math.cos(alpha + delta) + math.sin(alpha + delta) / np.tan(beta + phi))
    i = int(np.argmin(n))
    return float(n[i]), float(beta[i]), float(r[i]), float(rho[i])


def rankine_kp(phi):
    return (1 + math.sin(phi)) / (1 - math.sin(phi))


def coulomb_kp(phi, delta):
    """Coulomb's passive coefficient (planar wedge), vertical wall, level surface: the thrust
    K_p gamma H^2 / 2 inclined at delta to the wall's normal."""
    return math.cos(phi) ** 2 / (math.cos(delta) * (1 - math.sqrt(math.sin(phi + delta) * math.sin(phi) / math.cos(delta))) ** 2)


def _area_centroid(p):
    x, y = p[:, 0], p[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    c = x * y1 - x1 * y
    a = c.sum() / 2
    return a, ((x + x1) * c).sum() / (6 * a), ((y + y1) * c).sum() / (6 * a)


def logspiral_kp(phi, delta, n=400):
    """Terzaghi's (1943) log-spiral passive coefficient for a vertical wall of height H and a level
    surface, c = 0 (the trial-wedge method as in Das, Principles of Foundation Engineering): the
    failure surface is a log spiral r = r_B exp((theta - theta_B) tan phi) from the wall's heel B to
    a point C, continued by a plane CD to the surface at 45 deg - phi/2; ACD is a Rankine passive
    zone (A the wall's top), and the spiral's centre O lies on AC. With the Rankine thrust
    K_R gamma CC'^2/2 on the vertical CC' through C, the weight W of ABCC' and the wall's thrust
    P_p at H/3 inclined at delta (acting downwards on the rising soil), the moments about O balance
    (the spiral's reaction passes through O); K_p = 2 min over O of P_p / (gamma H^2). delta = 0
    gives Rankine's K_p (the spiral opens to a plane as O recedes); delta > 0 gives less than
    Coulomb's planar wedge. Returns (K_p, t) with t O's position along AC from A in units of H."""
    tr = math.pi / 4 - phi / 2
    kr, tp = rankine_kp(phi), math.tan(phi)
    A, B = np.array([0.0, 1.0]), np.array([0.0, 0.0])
    eac = np.array([math.cos(tr), -math.sin(tr)])

    def thrust(t):
        O = A + t * eac
        rb, thb = float(np.hypot(*(B - O))), math.atan2(B[1] - O[1], B[0] - O[0])
        if thb > -tr:
            return math.inf
        th = np.linspace(thb, -tr, n)
        r = rb * np.exp(tp * (th - thb))
        s = O + np.c_[r * np.cos(th), r * np.sin(th)]
        C = s[-1]
        if C[1] >= 1 or C[0] <= 0:
            return math.inf
        area, gx, gy = _area_centroid(np.vstack([A, s, [C[0], 1.0]]))
        hd = 1 - C[1]
        pd = 0.5 * kr * hd * hd

        def moment(f, x):
            return (x[0] - O[0]) * f[1] - (x[1] - O[1]) * f[0]

        mp = moment((math.cos(delta), -math.sin(delta)), (0.0, 1 / 3))
        if mp <= 1e-12:
            return math.inf
        p = -(moment((0.0, -abs(area)), (gx, gy)) + moment((-pd, 0.0), (C[0], C[1] + hd / 3))) / mp
        return p if p > 0 else math.inf

    ts = np.linspace(-200, 0.99 / math.sin(tr), 4000)
    v = np.array([thrust(t) for t in ts])
    i = int(np.argmin(v))
    lo, hi = ts[max(i - 1, 0)], ts[min(i + 1, len(ts) - 1)]
    for _ in range(80):
        a, b = lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo)
        if thrust(a) < thrust(b):
            hi = b
        else:
            lo = a
    t = 0.5 * (lo + hi)
    return 2 * thrust(t), t

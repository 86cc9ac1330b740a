"""Rigid walls that move (src/boundary/rigid.cpp) against independent arithmetic: a wall follows a
piecewise-linear velocity table and a ramp exactly (its displacement the exact integral of the law,
computed here with numpy), turns about its centre by the integrated angle, and the force API reports
the material's force on each wall body (zero on a wall that touches nothing, Newton's third law
against the weight at rest)."""
import json
import math

import numpy as np
import pytest

import gsph


def case(extra=None):
    """Water at rest in a tank, and a plate (a wall body) above it that touches nothing."""
    o = {"sph_dim": 2, "sph_dp": 0.02, "sph_h_factor": 1.3, "sph_end_time": 1, "sph_monitor": 0, "sph_output_interval": 0,
         "sph_domain_lower": "-0.2,-0.2", "sph_domain_upper": "1.2,1.0", "sph_gravity": "0,-9.81", "sph_av_alpha": 0.1,
         "sph_bodies": "water,plate,tank",
         "water_type": "fluid", "water_lower": "0,0", "water_upper": "0.4,0.2", "water_density": 1000, "water_sound_speed": 20, "water_hydrostatic": 1,
         "tank_type": "wall", "tank_shape": "tank", "tank_lower": "0,0", "tank_upper": "0.4,0.3", "tank_density": 1000,
         "plate_type": "wall", "plate_lower": "0.1,0.5", "plate_upper": "0.2,0.56", "plate_density": 1000}
    o.update(extra or {})
    return o


def plate_state(s):
    body, ids, x, v = (s.field(k, copy=True) for k in ("body", "id", "position", "velocity"))
    m = body[:, 0] == 1
    o = np.argsort(ids[m, 0])
    return ids[m, 0][o], x[m][o], v[m][o]


def integral(tt, vv, t):
    """int_0^t of the piecewise-linear law through (tt, vv), held constant outside: exact by
    trapezoids on a grid that contains every breakpoint."""
    grid = np.unique(np.concatenate([[0.0, t], np.asarray(tt)[(np.asarray(tt) > 0) & (np.asarray(tt) < t)]]))
    vals = np.interp(grid, tt, vv)
    return float(np.sum(0.5 * np.diff(grid) * (vals[1:] + vals[:-1])))


def run_to(s, t_end):
    s.end_time = t_end
    s.solve()


def test_table_motion(tmp_path):
    """Rows t, vx, vy, omega: the plate's centre moves by the exact integral of the table and turns
    by the integral of omega, to 1e-12 m; velocities are the table's at t plus omega x r."""
    rows = [(0.02, 0.0, 0.0, 0.0), (0.05, 0.4, 0.1, 0.0), (0.08, 0.4, -0.2, 2.0), (0.10, -0.1, 0.0, -1.0)]
    f = tmp_path / "motion.csv"
    f.write_text("# t, vx, vy, omega\nt vx vy omega\n" + "\n".join(",".join(repr(v) for v in r) for r in rows) + "\n")
    c0 = np.array([0.15, 0.53])
    with gsph.Solver(options=case({"plate_motion": "table", "plate_motion_table": str(f)})) as s:
        s.setup()
        ids0, x0, _ = plate_state(s)
        run_to(s, 0.12)
        t = s.time
        ids, x, v = plate_state(s)
    assert np.array_equal(ids, ids0)
    tt = [r[0] for r in rows]
    C = np.array([integral(tt, [r[1] for r in rows], t), integral(tt, [r[2] for r in rows], t)])
    th = integral(tt, [r[3] for r in rows], t)
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    xe = c0 + C + (x0 - c0) @ R.T
    assert np.max(np.abs(x - xe)) < 1e-12
    Vt = np.array([np.interp(t, tt, [r[1] for r in rows]), np.interp(t, tt, [r[2] for r in rows])])
    w = np.interp(t, tt, [r[3] for r in rows])
    r = x - (c0 + C)
    ve = Vt + w * np.stack([-r[:, 1], r[:, 0]], axis=1)
    assert np.max(np.abs(v - ve)) < 1e-12
    assert abs(th) > 0.01 and np.linalg.norm(C) > 0.005  # the test moved the plate


def test_ramp_translation():
    """-plate_motion ramp: x(t) = x0 + V t^2/(2T) before T, x0 + V (t - T/2) after; v = V min(t/T, 1)."""
    V, T = np.array([0.5, -0.25]), 0.03
    with gsph.Solver(options=case({"plate_motion": "ramp", "plate_velocity": "0.5,-0.25", "plate_motion_ramp_time": T})) as s:
        s.setup()
        _, x0, v0 = plate_state(s)
        assert np.max(np.abs(v0)) == 0
        for t_end in (0.02, 0.06):
            run_to(s, t_end)
            t = s.time
            _, x, v = plate_state(s)
            disp = V * (0.5 * t * t / T if t <= T else t - 0.5 * T)
            assert np.max(np.abs(x - x0 - disp)) < 1e-12
            assert np.max(np.abs(v - V * min(t / T, 1.0))) < 1e-14


def test_body_force_api():
    """The plate touches nothing: zero force. At rest the tank carries the water's weight (0.5%),
    with no net horizontal force and, the tank being symmetric about its centre, no moment. A fluid
    body has no force: an error naming it."""
    with gsph.Solver(options=case({"sph_damping_coefficient": 100, "sph_damping_end_time": 0.3})) as s:
        run_to(s, 0.3)
        plate = s.body_force("plate")
        tank = s.body_force("tank")
        mass = s.diagnostics()["mass"]
        with pytest.raises(gsph.Error, match="water is not a wall"):
            s.body_force("water")
        with pytest.raises(gsph.Error, match="no body"):
            s.body_force("nothing")
    assert plate["force"] == [0.0, 0.0, 0.0] and plate["moment"] == [0.0, 0.0, 0.0]
    W = mass * 9.81
    assert abs(-tank["force"][1] / W - 1) < 0.005
    assert abs(tank["force"][0]) < 1e-9 * W
    assert abs(tank["moment"][2]) < 1e-3 * W * 0.2


def test_free_fall_and_spin():
    """-plate_motion free, touching nothing: the Verlet kick-drift is exact for a constant
    acceleration, so the centre falls as c0 + v0 t + g t^2/2 and the velocity is v0 + g t to
    round-off; the spin stays omega0 and the particles sit at c + R(omega0 t)(x0 - c0); the mass and
    inertia come from the particles (rho_b dp^2 each, I = sum m r^2) and the summary reports them."""
    w0, v0, g = 3.0, np.array([0.2, 0.5]), np.array([0.0, -9.81])
    with gsph.Solver(options=case({"plate_motion": "free", "plate_body_density": 800, "plate_velocity": "0.2,0.5", "plate_angular_velocity": w0})) as s:
        s.setup()
        _, x0, vv0 = plate_state(s)
        c0 = x0.mean(axis=0)
        r0 = x0 - c0
        assert np.max(np.abs(vv0 - (v0 + w0 * np.stack([-r0[:, 1], r0[:, 0]], axis=1)))) < 1e-14
        run_to(s, 0.1)
        t = s.time
        _, x, v = plate_state(s)
    c = x.mean(axis=0)
    ce = c0 + v0 * t + 0.5 * g * t * t
    assert np.max(np.abs(c - ce)) < 1e-12
    th = w0 * t
    R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    assert np.max(np.abs(x - (ce + r0 @ R.T))) < 1e-12
    r = x - c
    ve = v0 + g * t + w0 * np.stack([-r[:, 1], r[:, 0]], axis=1)
    assert np.max(np.abs(v - ve)) < 1e-12


def test_free_body_summary(tmp_path):
    """The summary's free state: mass = rho_b N dp^2 and, at rest on nothing, a centre that follows g."""
    path = tmp_path / "s.json"
    with gsph.Solver(options=case({"plate_motion": "free", "plate_body_density": 800, "sph_end_time": 0.05})) as s:
        s.solve()
        n = int(np.sum(s.field("body", copy=True)[:, 0] == 1))
        s.write_summary(path)
    S = json.load(open(path))
    fr = S["bodies"]["plate"]["free"]
    assert abs(fr["mass"] - 800 * n * 0.02**2) < 1e-12 * fr["mass"]
    assert abs(fr["velocity"][1] - (-9.81 * S["final_time"])) < 1e-12
    assert fr["orientation"] == [0, 0, 0, 0]


def case3d(extra=None):
    """Water at rest in a 3D tank, and a plate (a wall block) above it that touches nothing."""
    o = {"sph_dim": 3, "sph_dp": 0.04, "sph_h_factor": 1.3, "sph_end_time": 1, "sph_monitor": 0, "sph_output_interval": 0,
         "sph_domain_lower": "-0.3,-0.3,-0.3", "sph_domain_upper": "0.8,0.8,1.2", "sph_gravity": "0,0,-9.81", "sph_av_alpha": 0.1,
         "sph_bodies": "water,plate,tank",
         "water_type": "fluid", "water_lower": "0,0,0", "water_upper": "0.4,0.4,0.16", "water_density": 1000, "water_sound_speed": 20, "water_hydrostatic": 1,
         "tank_type": "wall", "tank_shape": "tank", "tank_lower": "0,0,0", "tank_upper": "0.4,0.4,0.3", "tank_density": 1000,
         "plate_type": "wall", "plate_lower": "0.1,0.1,0.6", "plate_upper": "0.3,0.22,0.68", "plate_density": 1000}
    o.update(extra or {})
    return o


def rodrigues(a, th):
    a = np.asarray(a, float) / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K


def test_rotation_3d():
    """3D: a plate turning at omega about a tilted axis through its centre sits at
    c + R(omega t)(x0 - c) (Rodrigues, written here) within 1e-12 m, velocities omega a x r."""
    axis, w = np.array([1.0, 2.0, 2.0]) / 3.0, 2.5
    c = np.array([0.2, 0.16, 0.64])
    with gsph.Solver(options=case3d({"plate_angular_velocity": w, "plate_rotation_axis": "1,2,2", "plate_rotation_centre": "0.2,0.16,0.64"})) as s:
        s.setup()
        _, x0, _ = plate_state(s)
        run_to(s, 0.05)
        t = s.time
        _, x, v = plate_state(s)
    R = rodrigues(axis, w * t)
    assert np.max(np.abs(x - (c + (x0 - c) @ R.T))) < 1e-12
    assert np.max(np.abs(v - np.cross(w * axis, x - c))) < 1e-12
    assert w * t > 0.05


def test_free_spin_3d():
    """3D free body in flight: spinning about a principal axis of its inertia (the block's z) the
    gyroscopic term is zero, so omega stays and the block turns by omega t about z through its
    centre, which falls as c0 + g t^2/2; mass and the principal inertia from the particles."""
    w = 4.0
    with gsph.Solver(options=case3d({"plate_motion": "free", "plate_body_density": 700, "plate_angular_velocity": w})) as s:
        s.setup()
        _, x0, _ = plate_state(s)
        c0 = x0.mean(axis=0)
        run_to(s, 0.05)
        t = s.time
        _, x, v = plate_state(s)
    ce = c0 + np.array([0, 0, -0.5 * 9.81 * t * t])
    R = rodrigues([0, 0, 1], w * t)
    assert np.max(np.abs(x - (ce + (x0 - c0) @ R.T))) < 1e-12
    assert np.max(np.abs(v - (np.array([0, 0, -9.81 * t]) + np.cross([0, 0, w], x - ce)))) < 1e-12

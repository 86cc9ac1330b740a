"""The Python module against the driver and the C API: the same runs give the same bits, fields are
views of the solver's own storage, errors carry GSPH's message, monitors and exceptions work."""
import json
import os

import h5py
import numpy as np
import pytest

import gsph
from conftest import DRIVER, driver, example, options_list, summary_without_performance

# A short dam break with output (so the summary has a history): 584 particles, ~220 steps.
DAM = {"sph_dp": 0.0146, "sph_end_time": 0.1, "sph_output_interval": 0.05, "sph_output_format": "hdf5", "sph_monitor": 0}


def final_state(d):
    """(ids, position, velocity, density, time) of the last HDF5 output, sorted by id."""
    files = sorted(f for f in os.listdir(os.path.join(d, "h5")) if f.endswith(".h5"))
    with h5py.File(os.path.join(d, "h5", files[-1]), "r") as h:
        ids = np.asarray(h["/particle_fields/id"]).ravel().astype(np.int64)
        o = np.argsort(ids)
        return (ids[o], np.asarray(h["/particles/position"])[o], np.asarray(h["/particle_fields/velocity"])[o],
                np.asarray(h["/particle_fields/density"]).ravel()[o], float(np.ravel(h.attrs["time"])[0]))


def test_dambreak_summary_equals_driver(tmp_path):
    """solve() from Python writes the same summary as the gsph driver, bit for bit (every number but
    the performance block), and the same final output."""
    a, b = tmp_path / "driver", tmp_path / "python"
    driver(["-options_file_yaml", example("dambreak2d.yaml")] + options_list(DAM) + ["-sph_output_dir", a, "-sph_summary", a / "summary.json"])
    s = gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_dir=str(b), sph_summary=str(b / "summary.json")))
    s.solve()
    sa, sb = summary_without_performance(a / "summary.json"), summary_without_performance(b / "summary.json")
    assert sa["steps"] > 100 and len(sa["history"]["time"]) == 3
    assert sb == sa
    for x, y in zip(final_state(a), final_state(b)):
        assert np.array_equal(x, y)


def test_step_loop_and_views_equal_driver(tmp_path):
    """step() in a Python loop to the end time reaches the driver's final state bit for bit, read
    through the zero-copy field views."""
    a = tmp_path / "driver"
    driver(["-options_file_yaml", example("dambreak2d.yaml")] + options_list(DAM) + ["-sph_output_dir", a])
    s = gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_interval=0))
    s.setup()
    while s.time < s.end_time * (1 - 1e-12):
        s.step()
    ids, x, v, rho, t = final_state(a)
    assert s.time == t
    pid = s.field("id")
    o = np.argsort(pid[:, 0])
    assert np.array_equal(pid[o, 0], ids)
    assert np.array_equal(s.field("position")[o], x[:, :2])
    assert np.array_equal(s.field("velocity")[o], v[:, :2])
    assert np.array_equal(s.field("density")[o, 0], rho)


def test_fields_are_read_only_views():
    s = gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_interval=0, sph_end_time=0.005))
    s.setup()
    x, x2, rho = s.field("position"), s.field("position"), s.field("density")
    assert x.shape == (s.n_local, 2) and rho.shape == (s.n_local, 1)
    addr = lambda a: a.__array_interface__["data"][0]
    assert np.shares_memory(x, x2) and addr(rho) == addr(x) + 4 * 8  # one state block per particle: [x v rho]
    assert x.strides == (5 * 8, 8)  # bs = 2 dim + 1 doubles per particle, no copy
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    assert s.field("id").dtype == np.int64
    p = s.field("pressure")  # computed: a copy
    assert not np.shares_memory(p, x)
    # a live view blocks a step (the particles may move in memory), a copy does not
    keep = s.field("velocity", copy=True)
    with pytest.raises(gsph.Error, match="live field view"):
        s.step()
    col = x[:, 0]  # a view of the view keeps it alive
    del x, x2, rho
    with pytest.raises(gsph.Error, match="position"):
        s.step()
    del col
    s.step()
    assert s.step_number == 1 and keep.shape == (s.n_local, 2)
    assert set(s.fields()) == set(s.field_names())


def test_monitor_and_its_exception():
    s = gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_interval=0, sph_end_time=0.01))
    seen = []
    s.solve(monitor=lambda solver, step, t: seen.append((step, t, solver.field("velocity").max())))
    assert [k for k, _, _ in seen] == list(range(s.step_number + 1))
    assert seen[-1][1] == s.time and seen[0][2] == 0.0 and seen[-1][2] > 0
    # an exception in a monitor stops the run and comes back unchanged
    err = KeyError("stop here")

    def stop(solver, step, t):
        if step >= 25:
            raise err

    with pytest.raises(KeyError) as e:
        s.solve(end_time=0.05, monitor=stop)
    assert e.value is err and s.step_number == 25 and s.time < 0.05
    # the run goes on afterwards, to the new end time
    s.solve()
    assert s.time == pytest.approx(0.05, abs=1e-15)


def test_errors_carry_the_driver_message(tmp_path):
    """A bad option raises gsph.Error with the line the driver prints after 'gsph: error: '."""
    # (no unknown choice of a list: PETSc 3.18 overflows a heap buffer in PetscOptionsGetEList, issue 14)
    cases = [{"sph_end_time": -1}, {"water_density": 0}, {"sph_av_alpha": -1}, {"sph_dim": 4}, {"sph_cfl": 2}]
    for bad in cases:
        p = driver(["-options_file_yaml", example("dambreak2d.yaml"), "-sph_output_dir", tmp_path] + options_list(bad), check=False)
        assert p.returncode == 1
        line = [l for l in p.stderr.splitlines() if l.startswith("gsph: error: ")]
        assert len(line) == 1, p.stderr
        with pytest.raises(gsph.Error) as e:
            gsph.Solver(example("dambreak2d.yaml"), options=dict(bad, sph_output_dir=str(tmp_path)))
        assert str(e.value) == line[0][len("gsph: error: "):]
    with pytest.raises(gsph.Error, match="cannot read the file"):
        gsph.Solver(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("sph: [unclosed\n")
    with pytest.raises(gsph.Error, match="not a valid YAML options file"):
        gsph.Solver(bad)


def test_options_precedence_and_isolation():
    """case file < global database (petsc4py) < the options dict; a solver's dict stays its own."""
    from petsc4py import PETSc
    opts = PETSc.Options()
    opts["sph_cfl"] = 0.4
    opts["sph_av_alpha"] = 0.3
    try:
        s1 = gsph.Solver(example("dambreak2d.yaml"), options={"sph_av_alpha": 0.2, "sph_dp": 0.0146})
        assert float(s1.option("sph_cfl")) == 0.4          # global over the case's 0.5
        assert float(s1.option("sph_av_alpha")) == 0.2     # the dict over both
        assert s1.option("sph_output_dir") == "output/dambreak2d"  # the case file
        s2 = gsph.Solver(example("dambreak2d.yaml"))
        assert float(s2.option("sph_av_alpha")) == 0.3 and float(s2.option("sph_dp")) == 0.00365
        assert not opts.hasName("sph_dp")
    finally:
        opts.delValue("sph_cfl")
        opts.delValue("sph_av_alpha")
    s1.setup()
    assert s1.n_global == 584


def test_ts_is_petsc4py():
    from petsc4py import PETSc
    s = gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_interval=0, sph_end_time=0.003))
    ts = s.ts
    assert isinstance(ts, PETSc.TS) and ts.getType() == "sphverlet"
    assert ts.handle == s.ts.handle  # the solver's own TS, not a copy
    s.solve()
    assert ts.getTime() == s.time and ts.getStepNumber() == s.step_number
    s3 = gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_interval=0, ts_type="rk", ts_rk_type="3", sph_cfl=0.25))
    assert s3.ts.getType() == "rk"


def test_mpi4py_communicator():
    from mpi4py import MPI
    s = gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_interval=0), comm=MPI.COMM_SELF)
    assert s.comm.Get_size() == 1 and isinstance(s.comm, MPI.Comm)
    from petsc4py import PETSc
    gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_interval=0), comm=PETSc.COMM_SELF)
    with pytest.raises(TypeError):
        gsph.Solver(example("dambreak2d.yaml"), comm="world")


def test_checkpoint_restart(tmp_path):
    """A Python run restarted from a checkpoint ends where the uninterrupted one does, bit for bit."""
    common = dict(DAM, sph_dp=0.0073, sph_end_time=1, sph_max_steps=120, sph_output_interval=0)
    a = gsph.Solver(example("dambreak2d.yaml"), options=dict(common, sph_output_dir=str(tmp_path), sph_checkpoint_interval=60))
    a.solve()
    chk = tmp_path / "checkpoint_00000060.h5"
    assert chk.exists()
    b = gsph.Solver(example("dambreak2d.yaml"), options=dict(common, sph_output_dir=str(tmp_path / "b"), sph_restart=str(chk)))
    b.setup()
    assert b.step_number == 60
    b.solve()
    assert b.step_number == a.step_number == 120 and b.time == a.time
    ia, ib = np.argsort(a.field("id")[:, 0]), np.argsort(b.field("id")[:, 0])
    for f in ("id", "position", "velocity", "density"):
        assert np.array_equal(a.field(f)[ia], b.field(f)[ib]), f
    # a checkpoint written on demand reads back: same particles at the same time
    a.write_checkpoint(tmp_path / "now.h5")
    c = gsph.Solver(example("dambreak2d.yaml"), options=dict(common, sph_max_steps=121, sph_restart=str(tmp_path / "now.h5"))).setup()
    assert c.time == a.time and c.n_global == a.n_global


def test_soil_diagnostics_match_summary(tmp_path):
    """deposit, failure line, history and diagnostics equal what the summary writes for the same state."""
    opts = {"sph_dp": 0.008, "sph_end_time": 0.05, "sph_output_interval": 0.025, "sph_output_format": "hdf5",
            "sph_monitor": 0, "sph_output_dir": str(tmp_path), "sph_summary": str(tmp_path / "s.json")}
    s = gsph.Solver(example("aluminium_bars2d.yaml"), options=opts)
    s.solve()
    S = json.load(open(tmp_path / "s.json"))
    dep = s.deposit(0.008)
    assert dep["runout"] == pytest.approx(S["deposit"]["runout"], rel=1e-9)
    assert dep["core_height"] == pytest.approx(S["deposit"]["core_height"], rel=1e-9)
    assert np.allclose(dep["profile_h"], S["deposit"]["profile_h"], rtol=1e-5)
    fl = s.failure_line(0.008, 0.1)
    have = ~np.isnan(fl["row_x"])
    assert np.allclose(fl["row_x"][have], S["failure_line"]["row_x"], rtol=1e-5)
    h = s.history()
    assert np.allclose(h["time"], S["history"]["time"], rtol=1e-9) and len(h["time"]) == 3
    assert np.allclose(h["kinetic_energy"], S["history"]["kinetic_energy"], rtol=1e-9)
    d = s.diagnostics()
    assert d["kinetic_energy"] == S["kinetic_energy"] and d["particles"] == S["particles"] and d["mass"] == S["mass"]
    stress = s.field("stress")
    assert stress.shape == (s.n_local, 6) and stress[:, 1].min() < 0  # compression negative (tension positive)
    assert s.front() == S["front"]


def test_probe_and_oscillation(tmp_path):
    opts = {"sph_end_time": 0.02, "sph_output_interval": 0, "sph_monitor": 0, "sph_summary": str(tmp_path / "s.json")}
    s = gsph.Solver(example("elastic_beam2d.yaml"), options=opts)
    s.solve()
    p = s.probe()
    S = json.load(open(tmp_path / "s.json"))["probe"]
    assert p["id"] == S["id"] and list(p["x0"]) == S["x0"] and len(p["time"]) == S["samples"] == s.step_number + 1
    assert list(p["displacement"][-1]) == S["displacement"]
    assert gsph.Solver(example("dambreak2d.yaml"), options=DAM).probe() is None
    t = np.linspace(0, 1, 2001)
    o = gsph.analyze_oscillation(t, 0.3 + 0.1 * np.cos(2 * np.pi * t / 0.125))
    assert o["period"] == pytest.approx(0.125, rel=1e-4) and o["mean"] == pytest.approx(0.3, abs=1e-5)
    assert o["amplitude"] == pytest.approx(0.1, rel=1e-3) and o["maxima"] == 7  # the first sample is no extremum


def test_add_and_remove_particles():
    s = gsph.Solver(example("dambreak2d.yaml"), options=dict(DAM, sph_output_interval=0)).setup()
    n0 = s.n_global
    kind = s.field("kind")[:, 0]
    water = np.flatnonzero(kind == 0)[:3]
    x = s.field("position", copy=True)[water] + [0.0, 0.00365]
    del kind
    m0 = s.diagnostics()["mass"]
    s.add_particle_copies(water, x)
    assert s.n_global == n0 + 3 and s.diagnostics()["mass"] > m0
    s.remove_particles([0, 1])
    assert s.n_global == n0 + 1
    s.step()


def test_output_beside_a_taken_semaphore(tmp_path):
    """A Python run writes its files although a killed run left Open MPI's shared-file-pointer
    semaphore of those file names taken (the package opens files without that component,
    python/gsph/__init__.py; the same for the driver in regression_crash_safety). In a child
    interpreter under the time limit, since a hang there would stop this one."""
    import procguard
    from conftest import PYTHON
    from gsph_tests import take_semaphore
    name = "OMPIO_particles_000001.h5.tmp"
    assert take_semaphore(name)
    try:
        code = ("import gsph; gsph.initialize([\"child\"]); s = gsph.Solver(%r, options=%r); s.setup(); s.solve()"
                % (example("dambreak2d.yaml"), dict(DAM, sph_end_time=0.06, sph_output_interval=0.03, sph_output_dir=str(tmp_path))))
        p = procguard.run([PYTHON, "-c", code], timeout=120, retries=0, env=dict(os.environ, OMP_NUM_THREADS="1"))
        assert p.returncode == 0, p.stderr[-2000:]
        assert os.path.exists(tmp_path / "h5" / "particles_000001.h5") and os.path.exists(tmp_path / "h5" / "particles_000002.h5")
    finally:
        take_semaphore(name, unlink=True)

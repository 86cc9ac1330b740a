"""tools/gsph-post's figures (matplotlib PNG) and render, and the friction sweep driven from Python
(examples/python/friction_sweep.py): each figure is written, is a real picture, and shows the
numbers the tool prints."""
import json
import os

import h5py
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402

from conftest import POST, PYTHON, SOURCE, driver, example, run  # noqa: E402

DATA = os.path.join(SOURCE, "tests", "data")


def picture(path, min_size=(300, 400)):
    """The PNG as an array; it must be at least min_size pixels and not blank."""
    assert os.path.getsize(path) > 5000
    img = mpimg.imread(path)
    assert img.shape[0] >= min_size[0] and img.shape[1] >= min_size[1]
    assert img[..., :3].std() > 0.05  # drawn on, not one colour
    return img


@pytest.fixture(scope="module")
def dambreak(tmp_path_factory):
    d = tmp_path_factory.mktemp("dambreak")
    driver(["-options_file_yaml", example("dambreak2d.yaml"), "-sph_dp", 0.0146, "-sph_end_time", 0.27, "-sph_output_interval", 0.03,
            "-sph_output_format", "hdf5", "-sph_monitor", 0, "-sph_output_dir", d])
    return d


def test_dambreak_front_figure(dambreak):
    p = run([POST, "dambreak", str(dambreak), "--length", "0.146", "--tol", "1", "--ref", os.path.join(DATA, "dambreak_koshizuka_oka_1996.csv")])
    assert "figure: %s" % os.path.join(dambreak, "dambreak.png") in p.stdout
    picture(os.path.join(dambreak, "dambreak.png"))
    run([POST, "dambreak", str(dambreak), "--length", "0.146", "--tol", "1", "--no-png", "--png", str(dambreak / "none.png")])
    assert not os.path.exists(dambreak / "none.png")


def test_render_shows_the_field(dambreak):
    """render's colour range is the field's range over the non-wall particles of that step."""
    files = sorted(os.listdir(dambreak / "h5"))
    with h5py.File(dambreak / "h5" / files[5], "r") as h:
        kind = np.asarray(h["/particle_fields/kind"]).ravel()
        v = np.linalg.norm(np.asarray(h["/particle_fields/velocity"]), axis=1)[kind != 1]
        p = np.asarray(h["/particle_fields/pressure"]).ravel()[kind != 1]
    for args, ref in ((["--field", "velocity", "--step", "5"], v), (["--field", "pressure", "--step", "5"], p)):
        png = str(dambreak / ("render_%s.png" % args[1]))
        out = json.loads(run([POST, "render", str(dambreak), "--png", png] + args).stdout.splitlines()[-1])
        assert out["min"] == pytest.approx(ref.min()) and out["max"] == pytest.approx(ref.max()) and out["particles"] == len(kind)
        picture(png)
    bad = run([POST, "render", str(dambreak), "--field", "temperature"], check=False)
    assert bad.returncode != 0 and "has no field temperature" in bad.stderr


@pytest.fixture(scope="module")
def collapse(tmp_path_factory):
    d = tmp_path_factory.mktemp("collapse")
    driver(["-options_file_yaml", example("aluminium_bars2d.yaml"), "-sph_dp", 0.008, "-sph_end_time", 0.3, "-sph_output_interval", 0.05,
            "-sph_output_format", "hdf5", "-sph_monitor", 0, "-sph_output_dir", d, "-sph_summary", d / "s.json"])
    return d


def test_collapse_figures(collapse):
    run([POST, "collapse", str(collapse), "--dp", "0.008", "--png", str(collapse / "one.png")])
    run([POST, "collapse", str(collapse), "--dp", "0.008", "--history", "--png", str(collapse / "two.png"), "--json", str(collapse / "c.json")])
    one, two = picture(collapse / "one.png"), picture(collapse / "two.png")
    assert two.shape[1] > 1.4 * one.shape[1]  # the history panel beside the deposit
    c = json.load(open(collapse / "c.json"))
    assert len(c["history"]["time"]) == 7 and c["runout"] > 0.2
    # render of a tensor: the von Mises stress of the soil
    out = json.loads(run([POST, "render", str(collapse), "--field", "stress", "--png", str(collapse / "mises.png")]).stdout.splitlines()[-1])
    assert out["component"] == "mises" and out["max"] > out["min"] >= 0
    picture(collapse / "mises.png")


def test_probe_figure(tmp_path):
    driver(["-options_file_yaml", example("elastic_beam2d.yaml"), "-sph_end_time", 0.15, "-sph_output_interval", 0.0025,
            "-sph_output_format", "hdf5", "-sph_monitor", 0, "-sph_output_dir", tmp_path])
    p = run([POST, "probe", str(tmp_path), "--point", "0.2,0.01", "--period", "0.1181", "--json", str(tmp_path / "p.json")])
    out = json.load(open(tmp_path / "p.json"))
    assert out["analytic_period"] == 0.1181 and abs(out["period_error"]) < 0.1  # the case's tip period, within 10%
    picture(tmp_path / "probe.png")
    assert "figure:" in p.stdout


def test_friction_sweep_example(tmp_path):
    """Three friction angles from Python: the run-out falls as phi grows, each run is the case the
    driver runs with the same options, and the figure is drawn."""
    script = os.path.join(SOURCE, "examples", "python", "friction_sweep.py")
    run([PYTHON, script, "--angles", "15,25,35", "--dp", "0.008", "--end-time", "0.4", "--out", str(tmp_path)])
    res = json.load(open(tmp_path / "runout.json"))
    phi = [r["friction_angle_deg"] for r in res]
    runout = [r["runout"] for r in res]
    assert phi == [15, 25, 35] and runout[0] > runout[1] > runout[2] > 0.2
    picture(tmp_path / "runout.png")
    d = tmp_path / "driver"
    driver(["-options_file_yaml", example("aluminium_bars2d.yaml"), "-sph_dp", 0.008, "-sph_end_time", 0.4, "-sph_output_interval", 0,
            "-sph_monitor", 0, "-bars_friction_angle", 35, "-sph_output_dir", d, "-sph_summary", d / "s.json"])
    s = json.load(open(d / "s.json"))
    assert res[2]["runout"] == pytest.approx(s["deposit"]["runout"], rel=1e-9) and res[2]["steps"] == s["steps"]

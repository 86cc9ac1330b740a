"""mpiexec -n 2 /usr/bin/python3 script.py: the module on 2 ranks through an mpi4py communicator
gives the driver's 2-rank summary bit for bit."""
import json
import os

from conftest import PYTHON, driver, example, mpi, run, summary_without_performance


def test_two_ranks_equal_driver(tmp_path):
    a, b = tmp_path / "driver", tmp_path / "python"
    b.mkdir()
    driver(["-options_file_yaml", example("dambreak2d.yaml"), "-sph_dp", 0.0146, "-sph_end_time", 0.1, "-sph_output_interval", 0.05,
            "-sph_output_format", "hdf5", "-sph_monitor", 0, "-sph_output_dir", a, "-sph_summary", a / "summary.json"], ranks=2)
    run(mpi(2, [PYTHON, os.path.join(os.path.dirname(__file__), "mpi_script.py"), example("dambreak2d.yaml"), str(b)]))
    sa, sb = summary_without_performance(a / "summary.json"), summary_without_performance(b / "summary.json")
    assert sa["ranks"] == 2 and sb == sa
    r = json.load(open(b / "ranks.json"))
    assert [x["rank"] for x in r] == [0, 1] and all(x["size"] == 2 and x["ts_size"] == 2 for x in r)
    assert all(x["n_sum"] == x["n_global"] == sa["particles"] and x["unique_ids"] for x in r)
    assert all(0 < x["n_local"] < x["n_global"] for x in r)  # each rank its own particles
    assert all(x["steps"] == sa["steps"] + 1 for x in r)  # the monitor on every rank, from step 0
    assert all(x["error"] == "-sph_end_time -1. must be > 0" for x in r)


def test_petsc4py_initialised_first(tmp_path):
    """A script that initialises PETSc through petsc4py with its own options: GSPH uses that PETSc
    and those options (here the case's spacing and end time), and its TS is a petsc4py TS."""
    script = tmp_path / "first.py"
    script.write_text("""
import json, sys
import petsc4py
petsc4py.init([sys.argv[0], "-sph_dp", "0.0146", "-sph_end_time", "0.01", "-sph_monitor", "0", "-sph_output_interval", "0"])
from petsc4py import PETSc
PETSc.Options()["sph_cfl"] = 0.4
import gsph
s = gsph.Solver(sys.argv[1])
s.solve()
print(json.dumps({"n": s.n_global, "t": s.time, "cfl": s.option("sph_cfl"), "ts": type(s.ts).__name__,
                  "same_petsc": PETSc.Options().getReal("sph_end_time") == s.end_time}))
""")
    p = run([PYTHON, str(script), example("dambreak2d.yaml")])
    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert out == {"n": 584, "t": 0.01, "cfl": "0.4", "ts": "TS", "same_petsc": True}

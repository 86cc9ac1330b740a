"""Shared set-up of the Python tests (run by CTest: tests/CMakeLists.txt passes the paths in the
environment; by hand: GSPH_BUILD=build /usr/bin/python3 -m pytest tests/python)."""
import json
import os
import sys

import pytest

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.abspath(os.environ.get("GSPH_BUILD", os.path.join(SOURCE, "build")))
sys.path.insert(0, os.path.join(BUILD, "python"))
os.environ["PYTHONPATH"] = os.path.join(BUILD, "python") + os.pathsep + os.environ.get("PYTHONPATH", "")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ["OMPI_MCA_rmaps_base_oversubscribe"] = "1"
os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")

EXAMPLES = os.path.join(SOURCE, "examples")
DRIVER = os.environ.get("GSPH_DRIVER", os.path.join(BUILD, "gsph"))
POST = os.path.join(SOURCE, "tools", "gsph-post")
MPIEXEC = os.environ.get("GSPH_MPIEXEC", "mpiexec")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

sys.path.insert(0, os.path.join(SOURCE, "tests", "regression"))
import procguard  # noqa: E402  (the time limit and the report of a hung run, shared with the regression tests)
import gsph  # noqa: E402

gsph.initialize(["pytest"])  # PETSc without pytest's own command line in its options database


def example(name):
    return os.path.join(EXAMPLES, name)


def mpi(n, cmd):
    """cmd under mpiexec with n ranks (oversubscribed, unbound, as the regression tests run)."""
    return [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(n)] + cmd


def run(cmd, cwd=None, check=True):
    p = procguard.run([str(c) for c in cmd], cwd=cwd, env=dict(os.environ, OMP_NUM_THREADS="1"))
    if check and p.returncode != 0:
        raise AssertionError("%s exited with %d\n%s\n%s" % (" ".join(cmd), p.returncode, p.stdout[-3000:], p.stderr[-3000:]))
    return p


def driver(args, ranks=1, check=True):
    cmd = [DRIVER] + [str(a) for a in args]
    return run(mpi(ranks, cmd) if ranks > 1 else cmd, check=check)


def options_list(d):
    """A dict of options as the driver's command line."""
    out = []
    for k, v in d.items():
        out += ["-" + k.lstrip("-"), str(v)]
    return out


def summary_without_performance(path):
    with open(path) as fp:
        s = json.load(fp)
    s.pop("performance")
    return s


def pytest_terminal_summary(terminalreporter):
    """Runs that hung and were retried (procguard), listed even when the retry passed."""
    for line in procguard.HANGS:
        terminalreporter.write_line(line)

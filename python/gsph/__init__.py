"""GSPH from Python: smoothed particle hydrodynamics for soil and geomaterials, on PETSc.

    import gsph
    s = gsph.Solver("examples/dambreak2d.yaml", options={"sph_dp": 0.0073, "sph_end_time": 0.3})
    s.setup()
    s.solve(monitor=lambda s, step, t: print(step, t, s.diagnostics()["kinetic_energy"]))
    v = s.field("velocity")            # read-only NumPy view of the owned particles, shape (n, dim)

The module is a thin layer over GSPH's C API (include/gsph.h): a Solver is an SPH object, its
options are PETSc options, errors are raised as gsph.Error with GSPH's one-line message. PETSc is
initialised through petsc4py (with the script's command line, as the gsph driver takes its own)
unless it already is: then GSPH uses that PETSc and its options database.

Options of a solver, lowest precedence first: the case file (YAML), PETSc's global options database
(the command line, petsc4py's PETSc.Options()), the options dict given to the Solver. Each solver
keeps its own copy, so solvers made one after another (a parameter sweep) do not see each other's.
"""
import os
import sys
import weakref

import numpy as np

__all__ = ["Solver", "Error", "initialize", "analyze_oscillation", "version"]


class Error(RuntimeError):
    """A GSPH or PETSc error; str(e) is GSPH's one-line message (what gsph prints after 'gsph: error: ')."""


# Open MPI's settings of the gsph executables (src/driver/launch.h says why), unless the environment
# gives them: files opened without the shared-memory shared-file-pointer component, whose semaphore a
# killed run leaves taken for every later run that opens a file of the same name; and, for an
# interpreter started without mpiexec (an MPI singleton), no daemon forked in MPI_Init.
os.environ.setdefault("OMPI_MCA_sharedfp", "^sm")
if not any(k in os.environ for k in ("OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK")):
    os.environ.setdefault("OMPI_MCA_ess_singleton_isolated", "1")

from . import _gsph  # noqa: E402

_gsph._set_error_type(Error)
version = "%d.%d.%d" % _gsph.version
__version__ = version

_solvers = weakref.WeakSet()
_own_petsc = False


def initialize(args=None, comm=None):
    """Initialise PETSc for GSPH, unless it already is (by petsc4py, or an earlier call): through
    petsc4py with args (default: sys.argv, so a script's command-line options reach PETSc's options
    database as the gsph driver's do) and comm (an mpi4py communicator: PETSC_COMM_WORLD);
    without petsc4py, by GSPH itself. Called by the first Solver."""
    global _own_petsc
    if _gsph.petsc_initialized():
        _register_exit()
        return
    argv = list(sys.argv if args is None else args)
    try:
        import petsc4py
    except ImportError:  # pragma: no cover - petsc4py is a dependency; kept usable without it
        if comm is not None:
            raise Error("initialize(comm=...) needs petsc4py (python3-petsc4py)")
        _own_petsc = _gsph.initialize(argv)
    else:
        if "petsc4py.PETSc" not in sys.modules:
            petsc4py.init(argv, comm=comm)
        from petsc4py import PETSc  # noqa: F401  (initialises PETSc)
    _register_exit()


_exit_registered = False


def _register_exit():
    """Destroy the live solvers at exit, before PETSc is finalised (atexit runs in reverse order of
    registration, and petsc4py registered its finalisation when it was imported, before this)."""
    global _exit_registered
    if not _exit_registered:
        import atexit
        atexit.register(_finalize)
        _exit_registered = True


def _finalize():
    for s in list(_solvers):
        s._destroy_at_exit()
    if _own_petsc:
        _gsph.finalize()


def _mpi4py_comm(comm):
    if comm is None:
        return None
    if hasattr(comm, "tompi4py"):  # a petsc4py Comm
        return comm.tompi4py()
    return comm


def _option_value(v):
    if v is None:
        return None
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple, np.ndarray)):
        return ",".join(_option_value(x) for x in v)
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


class _Lease:
    """The base object of every zero-copy field array: alive while any view of the field is."""
    __slots__ = ("name", "owner", "__weakref__")

    def __init__(self, name, owner):
        self.name = name
        self.owner = owner  # the solver's C object: never freed under a live view


class Solver:
    """A GSPH solver (an SPH object of the C API).

    Solver(case=None, options=None, comm=None)
      case     a YAML case file (PETSc's -options_file_yaml); relative file names inside it are also
               looked for beside it, as with the gsph driver
      options  a dict of PETSc options, names with or without the leading '-' (the options of the
               case, e.g. {"sph_dp": 0.004, "bars_friction_angle": 30}); values: numbers, strings,
               booleans, lists (joined with commas), None for a flag without value
      comm     an mpi4py (or petsc4py) communicator; default PETSC_COMM_WORLD

    The options are read at construction (SPHSetFromOptions): a bad option raises gsph.Error here.
    """

    def __init__(self, case=None, options=None, comm=None):
        initialize()
        self._c = _gsph.Solver(_mpi4py_comm(comm))
        self._leases = weakref.WeakSet()
        self._monitors = []
        self._case = case
        if case is not None:
            self._c.insert_yaml(os.fspath(case))
        self._c.insert_global()
        for k, v in (options or {}).items():
            name = k if k.startswith("-") else "-" + k
            self._c.set_option(name, _option_value(v))
        if case is not None and not self._c.has_option("-sph_case_directory"):
            self._c.set_option("-sph_case_directory", os.path.dirname(os.fspath(case)) or ".")
        self._c.set_from_options()
        _solvers.add(self)

    # ------------------------------------------------------------------ life cycle
    def setup(self):
        """Create and distribute the particles (SPHSetUp); step() and solve() call it if needed."""
        self._c.setup()
        return self

    def step(self):
        """Advance one time step (SPHStep): no output, checkpoint or monitor of its own (write_output()
        writes one)."""
        self._check_views("step()")
        self._c.step(self._dispatch if self._monitors else None)
        return self

    def solve(self, end_time=None, monitor=None):
        """Run to end_time (default: the case's -sph_end_time; it becomes the solver's end time)
        with the output, checkpoints and summary the options ask for (SPHSolve). monitor(solver,
        step, time) is called after set-up (step 0, on a fresh run) and after every step, as the
        monitors of SPHMonitorSet; an exception it raises stops the run and is raised here."""
        self._check_views("solve()")
        if end_time is not None:
            self._c.set_end_time(float(end_time))
        added = monitor is not None
        if added:
            self._monitors.append(monitor)
        try:
            self._c.solve(self._dispatch if self._monitors else None)
        finally:
            if added:
                self._monitors.remove(monitor)
        return self

    def add_monitor(self, monitor):
        """Call monitor(solver, step, time) in every later solve(), as solve(monitor=...) does. (The C
        SPHStep calls no monitor today, so step() does not either; issue 14 changes SPHStep, and
        step() passes the monitors on already.)"""
        self._monitors.append(monitor)

    def destroy(self):
        """Free the solver (SPHDestroy); also done when it and its last field view are
        garbage-collected, and at exit."""
        if getattr(self, "_c", None) is not None:
            self._check_views("destroy()")
            self._c.destroy()
            self._c = None

    def _destroy_at_exit(self):
        if getattr(self, "_c", None) is not None:
            self._c.destroy()
            self._c = None

    def close(self):
        self.destroy()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.destroy()

    def _dispatch(self, step, time):
        for m in list(self._monitors):
            m(self, step, time)
        self._check_views("the next step (from a monitor)")

    def _check_views(self, what):
        live = sorted({l.name for l in self._leases})
        if live:
            raise Error("%s would move the particles under %d live field view(s) (%s): copy a field "
                        "you keep (numpy.array(view) or solver.field(name, copy=True)) and delete the views"
                        % (what, len(live), ", ".join(live)))

    # ------------------------------------------------------------------ state
    @property
    def time(self):
        return self._c.time()

    @property
    def step_number(self):
        return self._c.step_number()

    @property
    def dt(self):
        """The last time step."""
        return self._c.time_step()

    @property
    def end_time(self):
        return self._c.end_time()

    @end_time.setter
    def end_time(self, t):
        self._c.set_end_time(float(t))

    @property
    def dim(self):
        return self._c.dimension()

    @property
    def n_local(self):
        return self._c.number_of_particles()[0]

    @property
    def n_global(self):
        return self._c.number_of_particles()[1]

    @property
    def ts(self):
        """The solver's PETSc TS as a petsc4py TS (the same object, not a copy)."""
        return self._c.ts()

    @property
    def comm(self):
        """The solver's communicator as an mpi4py communicator."""
        return self._c.comm()

    def option(self, name):
        """The value (a string, or None if unset) of an option in this solver's database."""
        return self._c.get_option(name if name.startswith("-") else "-" + name)

    def view(self):
        """Print the solver (SPHView) to stdout."""
        self._c.view()

    # ------------------------------------------------------------------ particles
    def field_names(self):
        """Names of the particle fields: position, then the output fields in file order."""
        return self._c.field_names()

    def field(self, name, copy=False):
        """The owned particles' values of a field as a read-only array of shape (n, components).

        Fields stored in the particles (position, velocity, density, mass, h, id, body; stress,
        displacement and the materials' history in solid cases) are views of the solver's storage,
        without a copy: valid until the particles change, and step()/solve() refuse to run while a
        view is alive (copy what you keep, or pass copy=True). Computed fields (pressure, kind,
        rank) are copies."""
        lease = _Lease(name, self._c)
        a, is_view = self._c.field(name, lease)
        if copy:
            return np.array(a)
        if is_view:
            self._leases.add(lease)
        return a

    def fields(self, copy=True):
        """Every field as a dict name -> array (copies by default)."""
        return {n: self.field(n, copy=copy) for n in self.field_names()}

    def remove_particles(self, local_indices):
        """Remove owned particles by local index (SPHRemoveParticles; collective)."""
        self._check_views("remove_particles()")
        self._c.remove_particles([int(i) for i in local_indices])

    def refine_particles(self, local_indices):
        """Split owned particles now by the case's refinement pattern (SPHRefineParticles; collective;
        the case needs some -<body>_refine). Returns the number split over all ranks."""
        self._check_views("refine_particles()")
        return self._c.refine_particles([int(i) for i in local_indices])

    def add_particle_copies(self, sources, positions):
        """Add copies of owned particles sources (local indices) at positions (n x dim; collective)."""
        self._check_views("add_particle_copies()")
        self._c.add_particle_copies([int(i) for i in sources], np.asarray(positions, dtype=float))

    # ------------------------------------------------------------------ diagnostics
    def diagnostics(self):
        """Integral diagnostics of the moving particles (SPHGetDiagnostics) as a dict."""
        return self._c.diagnostics()

    def front(self, axis=0):
        """The surge front along axis (SPHComputeFront)."""
        return self._c.front(axis)

    def history(self):
        """The record at every output time (SPHGetHistory): time, kinetic_energy, potential_energy,
        front, failure_angle_deg (NaN without soil or before the line forms), solid_min_pair_distance,
        solid_isolated (SPHComputeSolidStructure; NaN without a solid), arrays."""
        return self._c.history()

    def deposit(self, dx, hmin=None):
        """The deposit (SPHComputeDeposit) over columns of width dx [m]: profile_x, profile_h,
        runout (far end of the last column at least hmin high; default max(2 mm, dx), the summary's),
        core_height, max_height, floor."""
        return self._c.deposit(float(dx), float(max(0.002, dx) if hmin is None else hmin))

    def failure_line(self, dx, plastic_strain=0.1):
        """The failure line (SPHComputeFailureLine): per row of height dx the smallest x of soil with
        equivalent plastic strain above the threshold (row_z, row_x; NaN where none), angle_deg."""
        return self._c.failure_line(float(dx), float(plastic_strain))

    def body_force(self, body):
        """The force [N; 2D: per metre] and moment [N m] the material exerted on the wall body in the
        last step (SPHGetBodyForce), the moment about its -<body>_rotation_centre: dict force, moment."""
        return self._c.body_force(str(body))

    def probe(self):
        """The probe of -sph_probe (SPHGetProbe): id, x0, time, displacement (n x 3); None without one."""
        return self._c.probe()

    # ------------------------------------------------------------------ files
    def write_output(self):
        """Write an output step now (SPHWriteOutput)."""
        self._c.write_output()

    def write_checkpoint(self, path):
        """Write a checkpoint (SPHWriteCheckpoint); continue from it with options {"sph_restart": path}."""
        self._c.write_checkpoint(os.fspath(path))

    checkpoint = write_checkpoint

    def write_summary(self, path):
        """Write the JSON summary now (SPHWriteSummary; solve() writes it at the end with -sph_summary)."""
        self._c.write_summary(os.fspath(path))


def analyze_oscillation(t, y):
    """Period, mean and amplitude of a sampled signal from its extrema (SPHAnalyzeOscillation)."""
    return _gsph.analyze_oscillation(np.asarray(t, dtype=float), np.asarray(y, dtype=float))

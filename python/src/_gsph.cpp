/*
   gsph._gsph: the Python extension over GSPH's C API (include/gsph.h). The Python package
   (python/gsph/__init__.py) builds the user-facing Solver on it; this file only translates:

   - every C call runs with a PETSc error handler that records the first message of the error
     (GSPH's one-line message, as the driver prints it after "gsph: error: ") and raises it as
     gsph.Error; the solver's own options database is pushed as PETSc's default during the call,
     so each solver sees its case file, the global options and its options dict, and nothing of
     another solver's;
   - a Python monitor runs from the C monitor (SPHMonitorSet) with the GIL taken back; an exception
     it raises stops the C call and is raised again, unchanged, when the call returns;
   - particle fields are NumPy arrays on the solver's own storage (SPHGetParticleFieldArray), with
     a base object chosen by the caller so that the package can tell when views are still alive;
   - the TS is a petsc4py TS, communicators are mpi4py communicators (their C APIs).
*/
#include <pybind11/pybind11.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <gsph.h>
#include <petsc4py/petsc4py.h>
#include <mpi4py/mpi4py.h>

#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace
{
PyObject *ErrorType = nullptr; /* gsph.Error, set by the package */

/* The first message of the error being raised; PETSc calls the handler once where the error is
   raised (PETSC_ERROR_INITIAL), then at every level it unwinds through. */
struct Capture {
  bool        set = false;
  std::string message;
} capture;

PetscErrorCode CaptureHandler(MPI_Comm, int, const char *, const char *, PetscErrorCode n, PetscErrorType p, const char *mess, void *)
{
  if (p == PETSC_ERROR_INITIAL && !capture.set) {
    capture.set = true;
    if (mess && mess[0]) capture.message = mess;
    else {
      const char *text = nullptr;
      PetscErrorMessage(n, &text, nullptr);
      capture.message = text ? text : "unknown error";
    }
  }
  return n;
}

[[noreturn]] void RaiseError(const std::string &msg)
{
  PyErr_SetString(ErrorType ? ErrorType : PyExc_RuntimeError, msg.c_str());
  throw py::error_already_set();
}

void Require(bool initialized)
{
  if (!initialized) RaiseError("PETSc is not initialised: import gsph (or call gsph.initialize()) first");
}

bool PetscIsUp()
{
  PetscBool init = PETSC_FALSE, fin = PETSC_FALSE;
  PetscInitialized(&init);
  PetscFinalized(&fin);
  return init && !fin;
}

MPI_Comm CommFrom(py::object comm)
{
  if (comm.is_none()) return PETSC_COMM_WORLD;
  if (import_mpi4py() < 0) throw py::error_already_set();
  MPI_Comm *c = PyMPIComm_Get(comm.ptr());
  if (!c) throw py::error_already_set();
  return *c;
}

class Solver
{
public:
  explicit Solver(py::object comm)
  {
    Require(PetscIsUp());
    comm_ = CommFrom(comm);
    Call([&] { return PetscOptionsCreate(&options_); }, false);
    Call([&] { return SPHCreate(comm_, &sph_); }, false);
    Call([&] { return SPHMonitorSet(sph_, Monitor, this, nullptr); });
  }
  ~Solver() { Destroy(); }
  Solver(const Solver &)            = delete;
  Solver &operator=(const Solver &) = delete;

  void Destroy()
  {
    /* after PetscFinalize (interpreter exit) there is nothing left to free */
    if (PetscIsUp()) {
      if (sph_) SPHDestroy(&sph_);
      if (options_) PetscOptionsDestroy(&options_);
    }
    sph_     = nullptr;
    options_ = nullptr;
  }

  /* The options database of this solver: the case file, then the global database, then the dict. */
  void InsertYAML(const std::string &file)
  {
    Call([&] {
      PetscBool exists;
      PetscFunctionBeginUser;
      PetscCall(PetscTestFile(file.c_str(), 'r', &exists));
      PetscCheck(exists, comm_, PETSC_ERR_FILE_OPEN, "-options_file_yaml %s: cannot read the file", file.c_str());
      PetscErrorCode ierr;
      PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
      ierr = PetscOptionsInsertFileYAML(comm_, options_, file.c_str(), PETSC_TRUE);
      PetscCall(PetscPopErrorHandler());
      PetscCheck(!ierr, comm_, PETSC_ERR_FILE_READ, "-options_file_yaml %s: not a valid YAML options file (PETSc's YAML parser rejected it)", file.c_str());
      PetscFunctionReturn(0);
    }, false);
  }
  void InsertGlobal()
  {
    Call([&] {
      char *all;
      PetscFunctionBeginUser;
      PetscCall(PetscOptionsGetAll(NULL, &all));
      PetscCall(PetscOptionsInsertString(options_, all));
      PetscCall(PetscFree(all));
      PetscFunctionReturn(0);
    }, false);
  }
  void SetOption(const std::string &name, py::object value)
  {
    std::string v;
    if (!value.is_none()) v = py::str(value);
    Call([&] { return PetscOptionsSetValue(options_, name.c_str(), value.is_none() ? NULL : v.c_str()); }, false);
  }
  py::object GetOption(const std::string &name)
  {
    char      buf[4096];
    PetscBool set = PETSC_FALSE;
    Call([&] { return PetscOptionsGetString(options_, NULL, name.c_str(), buf, sizeof(buf), &set); }, false);
    if (!set) return py::none();
    return py::str(buf);
  }
  bool HasOption(const std::string &name)
  {
    PetscBool set = PETSC_FALSE;
    Call([&] { return PetscOptionsHasName(options_, NULL, name.c_str(), &set); }, false);
    return set;
  }

  void SetFromOptions() { Call([&] { return SPHSetFromOptions(sph_); }); }
  void SetUp() { Call([&] { return SPHSetUp(sph_); }, true, true); }
  void Step(py::object monitor) { WithMonitor(monitor, [&] { return SPHStep(sph_); }); }
  void Solve(py::object monitor) { WithMonitor(monitor, [&] { return SPHSolve(sph_); }); }
  void View() { Call([&] { return SPHView(sph_, NULL); }); }
  void WriteOutput() { Call([&] { return SPHWriteOutput(sph_); }, true, true); }
  void WriteCheckpoint(const std::string &f) { Call([&] { return SPHWriteCheckpoint(sph_, f.c_str()); }, true, true); }
  void WriteSummary(const std::string &f) { Call([&] { return SPHWriteSummary(sph_, f.c_str()); }, true, true); }

  void SetEndTime(double t) { Call([&] { return SPHSetEndTime(sph_, t); }); }
  double EndTime() { return Real([&](PetscReal *v) { return SPHGetEndTime(sph_, v); }); }
  double Time() { return Real([&](PetscReal *v) { return SPHGetTime(sph_, v); }); }
  double TimeStep() { return Real([&](PetscReal *v) { return SPHGetTimeStep(sph_, v); }); }
  long   StepNumber() { return Int([&](PetscInt *v) { return SPHGetStepNumber(sph_, v); }); }
  long   Dimension() { return Int([&](PetscInt *v) { return SPHGetDimension(sph_, v); }); }
  py::tuple NumberOfParticles()
  {
    PetscInt nl = 0, ng = 0;
    Call([&] { return SPHGetNumberOfParticles(sph_, &nl, &ng); });
    return py::make_tuple(nl, ng);
  }

  std::vector<std::string> FieldNames()
  {
    PetscInt n = 0;
    Call([&] { return SPHGetNumberOfParticleFields(sph_, &n); });
    std::vector<std::string> names;
    for (PetscInt i = 0; i < n; i++) {
      const char *name;
      Call([&] { return SPHGetParticleFieldName(sph_, i, &name); });
      names.emplace_back(name);
    }
    return names;
  }

  /* A read-only array of the owned particles' values, shape (n, bs): on the solver's storage when
     the field lies there (base: the caller's object, which every view of it keeps alive), else a
     copy (SPHGetParticleField). Returns (array, is_view). */
  py::tuple Field(const std::string &name, py::object base)
  {
    PetscInt      n = 0, bs = 0, stride = 0;
    PetscDataType type = PETSC_REAL;
    const void   *data = nullptr;
    Call([&] { return SPHGetParticleFieldArray(sph_, name.c_str(), &n, &bs, &stride, &type, &data); });
    py::array a;
    bool      view = data && bs > 0;
    if (view) {
      py::dtype dt = type == PETSC_INT64 ? py::dtype::of<int64_t>() : type == PETSC_INT ? py::dtype::of<PetscInt>() : py::dtype::of<double>();
      static const double none = 0; /* numpy wants a pointer also for an empty array */
      const ssize_t        esz = dt.itemsize();
      a = py::array(dt, {(ssize_t)n, (ssize_t)bs}, {(ssize_t)stride * esz, esz}, n ? data : &none, base);
    } else {
      const PetscReal *v;
      Call([&] { return SPHGetParticleField(sph_, name.c_str(), &n, &bs, &v); });
      a = py::array_t<double>({(ssize_t)n, (ssize_t)bs});
      std::copy(v, v + (size_t)n * bs, (double *)a.mutable_data());
    }
    a.attr("flags").attr("writeable") = false;
    return py::make_tuple(a, view);
  }

  py::dict Diagnostics()
  {
    SPHDiagnostics d;
    Call([&] { return SPHGetDiagnostics(sph_, &d); }, true, true);
    py::dict r;
    r["time"] = d.time; r["step"] = d.step; r["particles"] = d.nglobal; r["moving_particles"] = d.nmoving;
    r["mass"] = d.mass; r["kinetic_energy"] = d.kinetic; r["potential_energy"] = d.potential;
    r["momentum"] = std::vector<double>(d.momentum, d.momentum + 3); r["max_speed"] = d.max_speed;
    r["max_position"] = std::vector<double>(d.max_x, d.max_x + 3);
    return r;
  }
  double Front(long axis)
  {
    PetscReal f = 0;
    Call([&] { return SPHComputeFront(sph_, (PetscInt)axis, &f); }, true, true);
    return f;
  }
  py::dict History()
  {
    PetscInt         n = 0, rec = 0;
    const PetscReal *h = nullptr;
    Call([&] { return SPHGetHistory(sph_, &n, &rec, &h); });
    static const char *names[] = {"time", "kinetic_energy", "potential_energy", "front", "failure_angle_deg", "solid_min_pair_distance", "solid_isolated"};
    py::dict r;
    for (PetscInt c = 0; c < rec && c < (PetscInt)(sizeof(names) / sizeof(names[0])); c++) {
      py::array_t<double> col(n);
      for (PetscInt k = 0; k < n; k++) col.mutable_at(k) = h[k * rec + c];
      r[names[c]] = col;
    }
    return r;
  }
  py::dict Deposit(double dx, double hmin)
  {
    SPHDeposit dep = {0, 0, 0, 0, nullptr, 0, 0, 0};
    Call([&] { return SPHComputeDeposit(sph_, dx, hmin, &dep); }, true, true);
    py::dict r;
    py::array_t<double> x(dep.ncol), hh(dep.ncol);
    for (PetscInt c = 0; c < dep.ncol; c++) {
      x.mutable_at(c)  = dep.x0 + (c + 0.5) * dep.dx;
      hh.mutable_at(c) = dep.profile_h[c];
    }
    r["dx"] = dep.dx; r["floor"] = dep.floor; r["runout"] = dep.runout; r["core_height"] = dep.core_height;
    r["max_height"] = dep.max_height; r["profile_x"] = x; r["profile_h"] = hh;
    Call([&] { return SPHDepositDestroy(&dep); });
    return r;
  }
  py::dict FailureLine(double dx, double eps)
  {
    SPHFailureLine fl = {0, 0, 0, 0, nullptr, 0};
    Call([&] { return SPHComputeFailureLine(sph_, dx, eps, &fl); }, true, true);
    py::dict r;
    py::array_t<double> z(fl.nrow), x(fl.nrow);
    for (PetscInt k = 0; k < fl.nrow; k++) {
      z.mutable_at(k) = (k + 0.5) * fl.dx;
      x.mutable_at(k) = fl.x[k];
    }
    r["dx"] = fl.dx; r["plastic_strain_threshold"] = fl.eps; r["floor"] = fl.floor; r["angle_deg"] = fl.angle_deg;
    r["row_z"] = z; r["row_x"] = x;
    Call([&] { return SPHFailureLineDestroy(&fl); });
    return r;
  }
  py::object Probe()
  {
    PetscInt64       id = -1;
    PetscReal        x0[3] = {0, 0, 0};
    PetscInt         n = 0;
    const PetscReal *data = nullptr;
    Call([&] { return SPHGetProbe(sph_, &id, x0, &n, &data); });
    if (id < 0) return py::none(); /* no -sph_probe */
    py::array_t<double> t(n), u({(ssize_t)n, (ssize_t)3});
    for (PetscInt k = 0; k < n; k++) {
      t.mutable_at(k) = data[4 * k];
      for (int d = 0; d < 3; d++) u.mutable_at(k, d) = data[4 * k + 1 + d];
    }
    py::dict r;
    r["id"] = id; r["x0"] = std::vector<double>(x0, x0 + 3); r["time"] = t; r["displacement"] = u;
    return r;
  }

  py::dict BodyForce(const std::string &name)
  {
    PetscReal f[3], m[3];
    Call([&] { return SPHGetBodyForce(sph_, name.c_str(), f, m); });
    py::dict r;
    r["force"] = std::vector<double>(f, f + 3); r["moment"] = std::vector<double>(m, m + 3);
    return r;
  }

  void RemoveParticles(const std::vector<PetscInt> &idx) { Call([&] { return SPHRemoveParticles(sph_, (PetscInt)idx.size(), idx.data()); }, true, true); }
  long long RefineParticles(const std::vector<PetscInt> &idx)
  {
    PetscInt64 total = 0;
    Call([&] { return SPHRefineParticles(sph_, (PetscInt)idx.size(), idx.data(), &total); }, true, true);
    return (long long)total;
  }
  void AddParticleCopies(const std::vector<PetscInt> &src, py::array_t<double, py::array::c_style | py::array::forcecast> x)
  {
    PetscInt dim = Dimension();
    if ((size_t)x.size() != src.size() * (size_t)dim) RaiseError("add_particle_copies: " + std::to_string(src.size()) + " sources need " + std::to_string(src.size() * dim) + " coordinates, got " + std::to_string(x.size()));
    Call([&] { return SPHAddParticleCopies(sph_, (PetscInt)src.size(), src.data(), x.data()); }, true, true);
  }

  py::object TS()
  {
    ::TS ts = nullptr;
    Call([&] { return SPHGetTS(sph_, &ts); });
    if (!ts) return py::none();
    if (import_petsc4py() < 0) throw py::error_already_set();
    PyObject *o = PyPetscTS_New(ts);
    if (!o) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(o);
  }
  py::object Comm()
  {
    if (import_mpi4py() < 0) throw py::error_already_set();
    PyObject *o = PyMPIComm_New(PetscObjectComm((PetscObject)sph_));
    if (!o) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(o);
  }

private:
  /* Run one C call with the capture handler and (if solver) this solver's options as the default
     database; release the GIL for the long ones. Raises gsph.Error, or a monitor's own exception. */
  template <class F>
  void Call(F &&f, bool solver = true, bool release = false)
  {
    if (!PetscIsUp()) RaiseError("PETSc has been finalised");
    if (solver && !sph_) RaiseError("the solver has been destroyed");
    capture = Capture();
    PetscPushErrorHandler(CaptureHandler, NULL);
    /* pushed once: a monitor's call into its own solver runs inside the solver's outer call */
    const bool push = solver && depth_++ == 0;
    if (push) PetscOptionsPush(options_);
    PetscErrorCode ierr;
    if (release) {
      py::gil_scoped_release nogil;
      ierr = f();
    } else ierr = f();
    if (push) PetscOptionsPop();
    if (solver) depth_--;
    PetscPopErrorHandler();
    if (pending_) {
      std::exception_ptr e = pending_;
      pending_             = nullptr;
      std::rethrow_exception(e);
    }
    if (ierr) RaiseError(capture.set ? capture.message : "GSPH error " + std::to_string((int)ierr));
  }
  double Real(const std::function<PetscErrorCode(PetscReal *)> &f)
  {
    PetscReal v = 0;
    Call([&] { return f(&v); });
    return v;
  }
  long Int(const std::function<PetscErrorCode(PetscInt *)> &f)
  {
    PetscInt v = 0;
    Call([&] { return f(&v); });
    return v;
  }
  template <class F>
  void WithMonitor(py::object monitor, F &&f)
  {
    monitor_ = monitor;
    try {
      Call(f, true, true);
    } catch (...) {
      monitor_ = py::none();
      throw;
    }
    monitor_ = py::none();
  }
  static PetscErrorCode Monitor(SPH, PetscInt step, PetscReal t, void *ctx)
  {
    Solver *s = (Solver *)ctx;
    PetscFunctionBeginUser;
    {
      py::gil_scoped_acquire gil;
      if (s->monitor_.is_none()) PetscFunctionReturn(0);
      try {
        s->monitor_(step, t);
      } catch (...) {
        s->pending_ = std::current_exception();
      }
    }
    PetscCheck(!s->pending_, PETSC_COMM_SELF, PETSC_ERR_USER, "the Python monitor raised an exception at step %" PetscInt_FMT, step);
    PetscFunctionReturn(0);
  }

  MPI_Comm           comm_    = MPI_COMM_NULL;
  SPH                sph_     = nullptr;
  PetscOptions       options_ = nullptr;
  py::object         monitor_ = py::none();
  int                depth_   = 0; /* calls of this solver in progress (a monitor's inside solve) */
  std::exception_ptr pending_;
};

py::dict AnalyzeOscillation(py::array_t<double, py::array::c_style | py::array::forcecast> t, py::array_t<double, py::array::c_style | py::array::forcecast> y)
{
  if (t.size() != y.size()) RaiseError("analyze_oscillation: " + std::to_string(t.size()) + " times but " + std::to_string(y.size()) + " values");
  SPHOscillation o;
  capture = Capture();
  PetscPushErrorHandler(CaptureHandler, NULL);
  PetscErrorCode ierr = SPHAnalyzeOscillation((PetscInt)t.size(), t.data(), y.data(), 1, &o);
  PetscPopErrorHandler();
  if (ierr) RaiseError(capture.message);
  py::dict r;
  r["period"] = o.period; r["mean"] = o.mean; r["amplitude"] = o.amplitude; r["maxima"] = o.nmax; r["minima"] = o.nmin;
  r["first_extremum_time"] = o.first_extremum_time;
  return r;
}

/* PETSc without petsc4py: initialise it here (the package prefers petsc4py's). */
bool Initialize(std::vector<std::string> args)
{
  PetscBool init;
  PetscInitialized(&init);
  if (init) return false;
  static std::vector<std::string> keep;
  static std::vector<char *>      argv;
  keep = std::move(args);
  if (keep.empty()) keep.push_back("gsph");
  for (auto &a : keep) argv.push_back(a.data());
  argv.push_back(nullptr);
  int    argc = (int)keep.size();
  char **pv   = argv.data();
  if (PetscInitialize(&argc, &pv, NULL, NULL)) RaiseError("PetscInitialize failed");
  return true;
}
void Finalize()
{
  if (PetscIsUp()) PetscFinalize();
}
} // namespace

PYBIND11_MODULE(_gsph, m)
{
  m.doc() = "GSPH's C API for the gsph package (use gsph.Solver)";
  m.attr("version") = py::make_tuple(GSPH_VERSION_MAJOR, GSPH_VERSION_MINOR, GSPH_VERSION_PATCH);
  m.def("_set_error_type", [](py::object t) {
    Py_XINCREF(t.ptr());
    ErrorType = t.ptr();
  });
  m.def("petsc_initialized", &PetscIsUp);
  m.def("initialize", &Initialize, py::arg("args"));
  m.def("finalize", &Finalize);
  m.def("analyze_oscillation", &AnalyzeOscillation, py::arg("t"), py::arg("y"));
  py::class_<Solver>(m, "Solver")
    .def(py::init<py::object>(), py::arg("comm") = py::none())
    .def("destroy", &Solver::Destroy)
    .def("insert_yaml", &Solver::InsertYAML)
    .def("insert_global", &Solver::InsertGlobal)
    .def("set_option", &Solver::SetOption)
    .def("get_option", &Solver::GetOption)
    .def("has_option", &Solver::HasOption)
    .def("set_from_options", &Solver::SetFromOptions)
    .def("setup", &Solver::SetUp)
    .def("step", &Solver::Step)
    .def("solve", &Solver::Solve)
    .def("view", &Solver::View)
    .def("write_output", &Solver::WriteOutput)
    .def("write_checkpoint", &Solver::WriteCheckpoint)
    .def("write_summary", &Solver::WriteSummary)
    .def("set_end_time", &Solver::SetEndTime)
    .def("end_time", &Solver::EndTime)
    .def("time", &Solver::Time)
    .def("time_step", &Solver::TimeStep)
    .def("step_number", &Solver::StepNumber)
    .def("dimension", &Solver::Dimension)
    .def("number_of_particles", &Solver::NumberOfParticles)
    .def("field_names", &Solver::FieldNames)
    .def("field", &Solver::Field)
    .def("diagnostics", &Solver::Diagnostics)
    .def("front", &Solver::Front)
    .def("history", &Solver::History)
    .def("deposit", &Solver::Deposit)
    .def("failure_line", &Solver::FailureLine)
    .def("body_force", &Solver::BodyForce)
    .def("probe", &Solver::Probe)
    .def("remove_particles", &Solver::RemoveParticles)
    .def("refine_particles", &Solver::RefineParticles)
    .def("add_particle_copies", &Solver::AddParticleCopies)
    .def("ts", &Solver::TS)
    .def("comm", &Solver::Comm);
}

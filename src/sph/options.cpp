/*
   Options: the checked readers of src/sph/options.h, the record of every option name GSPH reads,
   and the check that no option of the database is left unused (SPHOptionsCheckUnused), which
   SPHSetUp runs when -sph_options_strict is on (the default).

   An option is "unused" when the database holds it and nothing queried it (PetscOptionsLeftGet):
   a misspelled name (-sph_end_tme, a YAML key av_alpah), an option of a body that -sph_bodies does
   not list, an option of a shape the body does not have. The exceptions are the options PETSc 3.18
   reads only in PetscFinalize (measured: an option inserted after PetscInitialize that is left
   before PetscFinalize and not reported by -options_left after it), and the names an application
   registers with SPHOptionsRegister.

   The suggestion is the known name nearest in edit distance (optimal string alignment: one
   insertion, deletion, substitution or transposition of neighbours each). Known names: every
   option GSPH's readers queried in this process, the application's registered names, and PETSc's
   time-stepping options, collected (only when an unknown option needs a suggestion) from what a
   throw-away TS prints in help mode.
*/
#include "sphimpl.h"
#include <petscts.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

std::string Lower(std::string s)
{
  for (char &c : s) c = (char)std::tolower((unsigned char)c);
  return s;
}

/* Option names are case-insensitive in PETSc: the record keeps them in lower case. */
std::set<std::string> &Known()
{
  static std::set<std::string> known;
  return known;
}

/* SPHOptionsRegister: exact names, and prefixes (a name ending in '*') */
std::vector<std::string> &Registered()
{
  static std::vector<std::string> reg;
  return reg;
}

std::string FullName(const char prefix[], const char opt[])
{
  std::string s = "-";
  if (prefix) s += prefix;
  s += (opt && opt[0] == '-') ? opt + 1 : (opt ? opt : "");
  return s;
}

std::string FullName(PetscOptionItems *obj, const char opt[]) { return FullName(obj->prefix, opt); }

/* The value as given ("" when the option has none), and whether the option is in the database. */
PetscErrorCode Raw(PetscOptionItems *obj, const char opt[], std::string &val, PetscBool *set)
{
  std::vector<char> buf(4096, 0);

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetString(obj->options, obj->prefix, opt, buf.data(), buf.size(), set));
  val = *set ? buf.data() : "";
  PetscFunctionReturn(0);
}

/* Run a PETSc reader with errors returned, not raised (its messages name neither option nor value). */
template <class F>
PetscErrorCode Quietly(F &&f, PetscErrorCode *ierr)
{
  PetscFunctionBegin;
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  *ierr = f();
  PetscCall(PetscPopErrorHandler());
  PetscFunctionReturn(0);
}

/* A value present without a value ("-sph_cfl" alone, a YAML key with nothing after it). */
PetscErrorCode CheckHasValue(PetscOptionItems *obj, const char opt[], const char what[])
{
  std::string raw;
  PetscBool   set;

  PetscFunctionBegin;
  PetscCall(Raw(obj, opt, raw, &set));
  PetscCheck(!set || !raw.empty(), obj->comm, PETSC_ERR_ARG_WRONG, "%s needs a value (%s)", FullName(obj, opt).c_str(), what);
  PetscFunctionReturn(0);
}

} // namespace

void SPHOptionsKnown_Private(const char prefix[], const char opt[]) { Known().insert(Lower(FullName(prefix, opt))); }

PetscErrorCode SPHOptionsReal_Private(PetscOptionItems *obj, const char opt[], const char text[], const char man[], PetscReal current, PetscReal *value, PetscBool *set)
{
  PetscErrorCode ierr;
  PetscBool      flg = PETSC_FALSE, given;
  std::string    raw;

  PetscFunctionBegin;
  SPHOptionsKnown_Private(obj->prefix, opt);
  PetscCall(CheckHasValue(obj, opt, "a number"));
  PetscCall(Quietly([&]() { return PetscOptionsReal_Private(obj, opt, text, man, current, value, &flg); }, &ierr));
  PetscCall(Raw(obj, opt, raw, &given));
  PetscCheck(!ierr, obj->comm, PETSC_ERR_ARG_WRONG, "%s %s is not a number", FullName(obj, opt).c_str(), raw.c_str());
  PetscCheck(!flg || std::isfinite((double)*value), obj->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s %s is not a finite number", FullName(obj, opt).c_str(), raw.c_str());
  if (set) *set = flg;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHOptionsInt_Private(PetscOptionItems *obj, const char opt[], const char text[], const char man[], PetscInt current, PetscInt *value, PetscBool *set, PetscInt lb, PetscInt ub)
{
  PetscErrorCode ierr;
  PetscBool      flg = PETSC_FALSE, given;
  std::string    raw;

  PetscFunctionBegin;
  SPHOptionsKnown_Private(obj->prefix, opt);
  PetscCall(CheckHasValue(obj, opt, "an integer"));
  PetscCall(Raw(obj, opt, raw, &given));
  if (given) {
    /* PETSc's integer parser takes "1e3" and wraps values beyond the PetscInt range: read it here */
    char     *end = NULL;
    errno         = 0;
    long long v   = strtoll(raw.c_str(), &end, 10);
    const bool ok = end && end != raw.c_str() && *end == 0 && errno == 0;
    PetscCheck(ok || raw == "PETSC_DEFAULT" || raw == "PETSC_DECIDE" || raw == "PETSC_DETERMINE", obj->comm, PETSC_ERR_ARG_WRONG, "%s %s is not an integer", FullName(obj, opt).c_str(), raw.c_str());
    PetscCheck(!ok || (v >= PETSC_MIN_INT && v <= PETSC_MAX_INT), obj->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s %s is outside the integer range [%d, %d]", FullName(obj, opt).c_str(), raw.c_str(), (int)PETSC_MIN_INT, (int)PETSC_MAX_INT);
    PetscCheck(!ok || (v >= lb && v <= ub), obj->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s %s is outside [%" PetscInt_FMT ", %" PetscInt_FMT "]", FullName(obj, opt).c_str(), raw.c_str(), lb, ub);
  }
  PetscCall(Quietly([&]() { return PetscOptionsInt_Private(obj, opt, text, man, current, value, &flg, lb, ub); }, &ierr));
  PetscCheck(!ierr, obj->comm, PETSC_ERR_ARG_WRONG, "%s %s is not an integer", FullName(obj, opt).c_str(), raw.c_str());
  if (set) *set = flg;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHOptionsBool_Private(PetscOptionItems *obj, const char opt[], const char text[], const char man[], PetscBool current, PetscBool *value, PetscBool *set)
{
  PetscErrorCode ierr;
  PetscBool      flg = PETSC_FALSE, given;
  std::string    raw;

  PetscFunctionBegin;
  SPHOptionsKnown_Private(obj->prefix, opt);
  PetscCall(Quietly([&]() { return PetscOptionsBool_Private(obj, opt, text, man, current, value, &flg); }, &ierr));
  PetscCall(Raw(obj, opt, raw, &given));
  PetscCheck(!ierr, obj->comm, PETSC_ERR_ARG_WRONG, "%s %s is not a logical value (true or false, yes or no, 1 or 0)", FullName(obj, opt).c_str(), raw.c_str());
  if (set) *set = flg;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHOptionsString_Private(PetscOptionItems *obj, const char opt[], const char text[], const char man[], const char current[], char *value, size_t len, PetscBool *set)
{
  std::string raw;
  PetscBool   given;

  PetscFunctionBegin;
  SPHOptionsKnown_Private(obj->prefix, opt);
  PetscCall(Raw(obj, opt, raw, &given));
  PetscCheck(!given || raw.size() < len, obj->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s: the value (%zu characters) is longer than the %zu this option takes", FullName(obj, opt).c_str(), raw.size(), len - 1);
  PetscCall(PetscOptionsString_Private(obj, opt, text, man, current, value, len, set));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHOptionsEList_Private(PetscOptionItems *obj, const char opt[], const char ltext[], const char man[], const char *const *list, PetscInt ntext, const char current[], PetscInt *value, PetscBool *set)
{
  std::string raw;
  PetscBool   given, found = PETSC_FALSE;
  PetscInt    k;

  PetscFunctionBegin;
  SPHOptionsKnown_Private(obj->prefix, opt);
  PetscCall(Raw(obj, opt, raw, &given));
  if (given) {
    /* checked here: PETSc 3.18's own error path (PetscOptionsGetEList) writes past its buffer; and
       PetscEListFind takes an empty value for the first choice */
    PetscCall(PetscEListFind(ntext, list, raw.c_str(), &k, &found));
    if (!found || raw.empty()) {
      std::string choices;
      for (PetscInt i = 0; i < ntext; i++) choices += std::string(i ? ", " : "") + list[i];
      SETERRQ(obj->comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "%s %s is not one of %s", FullName(obj, opt).c_str(), raw.empty() ? "(no value)" : raw.c_str(), choices.c_str());
    }
  }
  PetscCall(PetscOptionsEList_Private(obj, opt, ltext, man, list, ntext, current, value, set));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHOptionsRealArray_Private(PetscOptionItems *obj, const char opt[], const char text[], const char man[], PetscReal value[], PetscInt *n, PetscBool *set)
{
  PetscErrorCode ierr;
  PetscBool      flg = PETSC_FALSE, given;
  std::string    raw;
  const PetscInt nmax = *n;
  /* one more slot than the caller has, so that a value too many is seen rather than dropped */
  std::vector<PetscReal> buf(nmax + 1, 0.0);
  PetscInt               cnt = obj->printhelp ? nmax : nmax + 1;

  PetscFunctionBegin;
  SPHOptionsKnown_Private(obj->prefix, opt);
  PetscCall(CheckHasValue(obj, opt, "comma-separated numbers"));
  std::copy(value, value + nmax, buf.begin());
  PetscCall(Quietly([&]() { return PetscOptionsRealArray_Private(obj, opt, text, man, buf.data(), &cnt, &flg); }, &ierr));
  PetscCall(Raw(obj, opt, raw, &given));
  PetscCheck(!ierr, obj->comm, PETSC_ERR_ARG_WRONG, "%s %s is not a list of numbers", FullName(obj, opt).c_str(), raw.c_str());
  if (flg) {
    PetscCheck(cnt <= nmax, obj->comm, PETSC_ERR_ARG_SIZ, "%s %s has more than the %" PetscInt_FMT " values it takes", FullName(obj, opt).c_str(), raw.c_str(), nmax);
    for (PetscInt k = 0; k < cnt; k++) PetscCheck(std::isfinite((double)buf[k]), obj->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s %s: value %" PetscInt_FMT " is not a finite number", FullName(obj, opt).c_str(), raw.c_str(), k);
    std::copy(buf.begin(), buf.begin() + cnt, value);
    *n = cnt;
  } else *n = PetscMin(cnt, nmax);
  if (set) *set = flg;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHOptionsStringArray_Private(PetscOptionItems *obj, const char opt[], const char text[], const char man[], char *value[], PetscInt *n, PetscBool *set)
{
  PetscBool      flg = PETSC_FALSE, given;
  std::string    raw;
  const PetscInt nmax = *n;
  std::vector<char *> buf(nmax + 1, nullptr);
  PetscInt            cnt = obj->printhelp ? nmax : nmax + 1;

  PetscFunctionBegin;
  SPHOptionsKnown_Private(obj->prefix, opt);
  PetscCall(PetscOptionsStringArray_Private(obj, opt, text, man, buf.data(), &cnt, &flg));
  PetscCall(Raw(obj, opt, raw, &given));
  if (flg && cnt > nmax) {
    for (PetscInt k = 0; k < cnt; k++) PetscCall(PetscFree(buf[k]));
    SETERRQ(obj->comm, PETSC_ERR_ARG_SIZ, "%s %s has more than the %" PetscInt_FMT " names it takes", FullName(obj, opt).c_str(), raw.c_str(), nmax);
  }
  for (PetscInt k = 0; k < cnt && k < nmax; k++) {
    /* "water, tank": the names without the spaces around them */
    char  *v = buf[k];
    size_t a = 0, e = strlen(v);
    while (a < e && std::isspace((unsigned char)v[a])) a++;
    while (e > a && std::isspace((unsigned char)v[e - 1])) e--;
    memmove(v, v + a, e - a);
    v[e - a] = 0;
    value[k] = v;
  }
  *n = PetscMin(cnt, nmax);
  if (set) *set = flg;
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------------------------------------- */
namespace {

/* The options PETSc 3.18 reads in PetscFinalize (and the modifiers read with them): present but not
   yet used while the application runs. */
const char *const kFinalizeOptions[] = {"citations", "get_total_flops", "info_exclude", "log", "log_all", "log_exclude", "log_summary", "log_view", "log_view_memory", "log_view_gpu_time",
                                        "log_threshold", "malloc_dump", "malloc_info", "malloc_test", "malloc_view", "malloc_view_threshold", "memory_view", "mpidump", "no_signal_handler",
                                        "nox", "nox_warning", "objects_dump", "options_left", "options_view", "x_virtual"};

/* Options PETSc reads in PetscInitialize, which are never left unused, but are names to suggest. */
const char *const kOtherPETScOptions[] = {"help", "version", "info", "malloc_debug", "log_trace", "options_file", "options_file_yaml", "options_monitor", "on_error_abort", "fp_trap", "check_pointer_intensity", "skip_petscrc"};

bool Registered(const std::string &name)
{
  for (const std::string &r : Registered()) {
    if (!r.empty() && r.back() == '*') {
      if (name.compare(0, r.size() - 1, r, 0, r.size() - 1) == 0) return true;
    } else if (name == r) return true;
  }
  return false;
}

/* Optimal string alignment distance. */
size_t Distance(const std::string &a, const std::string &b)
{
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
  for (size_t i = 0; i <= n; i++) d[i][0] = i;
  for (size_t j = 0; j <= m; j++) d[0][j] = j;
  for (size_t i = 1; i <= n; i++)
    for (size_t j = 1; j <= m; j++) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j]           = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

/* Capture of help output: option names (a '-' and a letter, up to a space, '<', ':' or '=') in
   whatever PETSc prints through PetscHelpPrintf and to stdout while the capture is on. */
std::set<std::string> *capture = nullptr;
PetscErrorCode (*saved_vfprintf)(FILE *, const char[], va_list) = nullptr;

void Harvest(const char *s)
{
  for (const char *p = s; *p; p++) {
    if (*p != '-' || !std::isalpha((unsigned char)p[1]) || (p > s && !std::isspace((unsigned char)p[-1]))) continue;
    const char *q = p + 1;
    while (*q && (std::isalnum((unsigned char)*q) || *q == '_')) q++;
    std::string name = Lower(std::string(p, q));
    if (name.compare(0, 14, "-gsph_collect_") == 0) name = "-" + name.substr(14);
    capture->insert(name);
    p = q - 1;
  }
}

PetscErrorCode CaptureHelp(MPI_Comm comm, const char fmt[], ...)
{
  char    buf[8192];
  va_list ap;
  (void)comm;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  Harvest(buf);
  return 0;
}

PetscErrorCode CaptureVFPrintf(FILE *fd, const char fmt[], va_list ap)
{
  if (fd != stdout && fd != PETSC_STDOUT) return saved_vfprintf(fd, fmt, ap);
  char buf[8192];
  vsnprintf(buf, sizeof(buf), fmt, ap);
  Harvest(buf);
  return 0;
}

/* PETSc's time-stepping option names, from the help of throw-away TS objects (once per process). */
PetscErrorCode CollectPETScNames(std::set<std::string> &names)
{
  static std::set<std::string> petsc;
  static bool                  done = false;
  const char *const            types[] = {"rk", "ssp", "euler"};

  PetscFunctionBegin;
  if (!done) {
    done = true;
    PetscErrorCode (*saved_help)(MPI_Comm, const char[], ...) = PetscHelpPrintf;
    saved_vfprintf                                            = PetscVFPrintf;
    capture                                                   = &petsc;
    PetscHelpPrintf                                           = CaptureHelp;
    PetscVFPrintf                                             = CaptureVFPrintf;
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    for (const char *t : types) {
      PetscOptions opts = NULL;
      TS           ts   = NULL;
      if (PetscOptionsCreate(&opts)) break;
      /* a prefix of its own: PETSc prints each (prefix, title) of help once per process, and the
         solver's TS has been through TSSetFromOptions already */
      if (!PetscOptionsSetValue(opts, "-help", NULL) && !PetscOptionsSetValue(opts, "-gsph_collect_ts_type", t) && !TSCreate(PETSC_COMM_SELF, &ts) && !PetscObjectSetOptions((PetscObject)ts, opts) &&
          !TSSetOptionsPrefix(ts, "gsph_collect_"))
        (void)TSSetFromOptions(ts);
      (void)TSDestroy(&ts);
      (void)PetscOptionsDestroy(&opts);
    }
    PetscCall(PetscPopErrorHandler());
    PetscHelpPrintf = saved_help;
    PetscVFPrintf   = saved_vfprintf;
    capture         = nullptr;
  }
  names.insert(petsc.begin(), petsc.end());
  PetscFunctionReturn(0);
}

std::string Prefix(const std::string &name) /* "-water_density" -> "water_"; "" if none */
{
  const size_t u = name.find('_', 1);
  return u == std::string::npos ? "" : name.substr(1, u);
}

} // namespace

PetscErrorCode SPHOptionsRegister(const char name[])
{
  PetscFunctionBegin;
  PetscValidCharPointer(name, 1);
  PetscCheck(name[0] == '-' && name[1], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SPHOptionsRegister: %s is not an option name (-name, or -prefix_* for every option of a prefix)", name);
  Registered().push_back(Lower(name));
  PetscFunctionReturn(0);
}

static PetscErrorCode Explain(const std::vector<std::pair<std::string, std::string>> &, bool, std::string &);
static PetscErrorCode Unused(std::vector<std::pair<std::string, std::string>> &);

PetscErrorCode SPHOptionsCheckUnused(MPI_Comm comm)
{
  std::vector<std::pair<std::string, std::string>> unknown;

  PetscFunctionBegin;
  PetscCall(Unused(unknown));
  if (unknown.empty()) PetscFunctionReturn(0);

  std::string msg;
  PetscCall(Explain(unknown, false, msg));
  SETERRQ(comm, PETSC_ERR_ARG_WRONG, "unknown option%s %s", unknown.size() > 1 ? "s" : "", msg.c_str());
}

/* The unknown options, each with the nearest known name (only those that have one, with close). */
static PetscErrorCode Explain(const std::vector<std::pair<std::string, std::string>> &unknown, bool close, std::string &msg)
{
  PetscFunctionBegin;
  std::set<std::string> known = Known();
  for (const char *f : kFinalizeOptions) known.insert(std::string("-") + f);
  for (const char *f : kOtherPETScOptions) known.insert(std::string("-") + f);
  for (const std::string &r : Registered())
    if (!r.empty() && r.back() != '*') known.insert(r);
  PetscCall(CollectPETScNames(known));
  std::set<std::string> prefixes;
  for (const std::string &k : known) prefixes.insert(Prefix(k));
  for (const auto &u : unknown) {
    const std::string lname = Lower(u.first);
    std::string       best;
    size_t            dbest = (size_t)-1;
    for (const std::string &k : known) {
      const size_t d = Distance(lname, k);
      if (d < dbest || (d == dbest && k < best)) {
        dbest = d;
        best  = k;
      }
    }
    const size_t tol = std::max<size_t>(2, (lname.size() - 1) / 5);
    if (close && !(!best.empty() && dbest <= tol && !known.count(lname))) continue;
    msg += msg.empty() ? "" : "; ";
    msg += u.first + (u.second.empty() ? "" : " " + u.second);
    if (!best.empty() && dbest <= tol) msg += " (did you mean " + best + "?)";
    else if (!Prefix(lname).empty() && !prefixes.count(Prefix(lname))) msg += " (no body, cutting shape or solver reads options with the prefix " + Prefix(lname) + ")";
    else if (!best.empty() && dbest <= 2 * tol) msg += " (nearest known option: " + best + ")";
  }
  PetscFunctionReturn(0);
}

/* The options left unused so far, less PETSc's finalize-time ones and the registered ones. */
static PetscErrorCode Unused(std::vector<std::pair<std::string, std::string>> &unknown)
{
  PetscInt n;
  char   **names, **values;

  PetscFunctionBegin;
  unknown.clear();
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  for (PetscInt i = 0; i < n; i++) {
    const std::string name = Lower(std::string("-") + names[i]);
    bool              skip = Registered(name);
    for (const char *f : kFinalizeOptions) skip = skip || name == std::string("-") + f;
    if (!skip) unknown.emplace_back(std::string("-") + names[i], values[i] ? values[i] : "");
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscFunctionReturn(0);
}

PetscErrorCode SPHOptionsMisspelled_Private(const char error[], std::string &hint)
{
  std::vector<std::pair<std::string, std::string>> unknown;
  const char                                      *m = strstr(error, "missing required option -");

  PetscFunctionBegin;
  hint.clear();
  if (!m) PetscFunctionReturn(0);
  /* the option the error asks for, and an unused option one slip away from it */
  const char *b = m + strlen("missing required option ");
  const char *e = b + 1;
  while (*e && (std::isalnum((unsigned char)*e) || *e == '_')) e++;
  const std::string want = Lower(std::string(b, e));
  PetscCall(Unused(unknown));
  for (const auto &u : unknown) {
    const std::string lname = Lower(u.first);
    if (Distance(lname, want) <= std::max<size_t>(2, (want.size() - 1) / 5)) hint += "; the unknown option " + u.first + (u.second.empty() ? "" : " " + u.second) + " may be meant";
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SPHOptionsKeepError_Private(MPI_Comm comm, int line, const char *fun, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  char *msg = (char *)ctx;
  (void)comm; (void)line; (void)fun; (void)file;
  if (p == PETSC_ERROR_INITIAL && !msg[0]) snprintf(msg, 1024, "%s", mess && mess[0] ? mess : "unknown error");
  return n;
}

PetscErrorCode SPHOptionsSetFromOptions_Private(SPH sph)
{
  PetscFunctionBegin;
  PetscOptionsBegin(PetscObjectComm((PetscObject)sph), NULL, "Options checking", "SPH");
  PetscCall(PetscOptionsBool("-sph_options_strict", "Refuse options that nothing reads (misspelled names, options of bodies not listed); SPHOptionsRegister registers an application's own", "SPHOptionsRegister", sph->options_strict, &sph->options_strict, NULL));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------------------------------------- */
/* The option names of the command line (PETSc's rule: a valid key, then its value unless the next
   argument is a key), and of any -options_file it names: what a case file must not override. */
static PetscErrorCode CommandLineNames(MPI_Comm comm, int argc, char **argv, std::set<std::string> &names)
{
  PetscFunctionBegin;
  for (int i = 1; i < argc; i++) {
    PetscBool key, next = PETSC_FALSE;
    PetscCall(PetscOptionsValidKey(argv[i], &key));
    if (!key) continue;
    std::string name = argv[i];
    if (name.size() > 1 && name[1] == '-') name.erase(0, 1);
    for (char &c : name) c = (char)tolower((unsigned char)c);
    if (i + 1 < argc) PetscCall(PetscOptionsValidKey(argv[i + 1], &next));
    if (name == "-options_file" && i + 1 < argc && !next) {
      PetscOptions o;
      PetscInt     nl;
      char       **ln, **lv;
      PetscCall(PetscOptionsCreate(&o));
      PetscCall(PetscOptionsInsertFile(comm, o, argv[i + 1], PETSC_FALSE));
      PetscCall(PetscOptionsLeftGet(o, &nl, &ln, &lv));
      for (PetscInt k = 0; k < nl; k++) names.insert(std::string("-") + ln[k]);
      PetscCall(PetscOptionsLeftRestore(o, &nl, &ln, &lv));
      PetscCall(PetscOptionsDestroy(&o));
    }
    names.insert(name);
  }
  PetscFunctionReturn(0);
}

/* Insert a YAML case file under the options of the command line: each option of the file is set
   unless the command line gives it (the command line wins, as with PETSc's own -options_file_yaml).
   The file is parsed into an options database of its own first, so that a file that does not parse
   or holds no option is an error naming it, and no argument is ever re-split at its spaces. */
PetscErrorCode SPHOptionsInsertCase(MPI_Comm comm, const char file[], int argc, char **argv)
{
  PetscErrorCode ierr;
  std::set<std::string> cmdline;
  PetscOptions   o;
  PetscInt       n;
  char         **names, **values;

  PetscFunctionBegin;
  PetscCall(CommandLineNames(comm, argc, argv, cmdline));
  PetscCheck(file[0], comm, PETSC_ERR_FILE_OPEN, "-options_file_yaml: empty file name");
  PetscCheck(access(file, R_OK) == 0, comm, PETSC_ERR_FILE_OPEN, "-options_file_yaml %s: cannot read the file", file);
  PetscCall(PetscOptionsCreate(&o));
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = PetscOptionsInsertFileYAML(comm, o, file, PETSC_TRUE);
  PetscCall(PetscPopErrorHandler());
  if (ierr) PetscCall(PetscOptionsDestroy(&o));
  PetscCheck(!ierr, comm, PETSC_ERR_FILE_READ, "-options_file_yaml %s: not a valid YAML options file (PETSc's YAML parser rejected it)", file);
  PetscCall(PetscOptionsLeftGet(o, &n, &names, &values));
  const PetscInt count = n;
  for (PetscInt i = 0; i < n; i++) {
    std::string name = std::string("-") + names[i];
    for (char &c : name) c = (char)tolower((unsigned char)c);
    if (!cmdline.count(name)) PetscCall(PetscOptionsSetValue(NULL, (std::string("-") + names[i]).c_str(), values[i]));
  }
  PetscCall(PetscOptionsLeftRestore(o, &n, &names, &values));
  PetscCall(PetscOptionsDestroy(&o));
  PetscCheck(count > 0, comm, PETSC_ERR_FILE_UNEXPECTED, "-options_file_yaml %s: the file holds no options (an empty case)", file);
  PetscFunctionReturn(0);
}


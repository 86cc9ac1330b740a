/*
   gsph: run a case.

     gsph -options_file_yaml case.yaml [-sph_... overrides] [-help] [-log_view]

   With no case (no -sph_bodies anywhere) it runs the default case, examples/aluminium_bars2d.yaml.
   Errors print one line "gsph: error: ..." and exit with status 1 (-gsph_traceback for PETSc's
   full traceback instead). The YAML case files are read here, after PetscInitialize, so that a file
   that is missing, does not parse or is empty gets the same one-line error; an option of a case
   file is set only where the command line does not give it, so the command line keeps its
   precedence over the file, as in PETSc's own -options_file_yaml, and every argument reaches PETSc
   as it was given (with its spaces).
*/
#include <gsph.h>
#include <cctype>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <vector>
#include <unistd.h>

static const char help[] = "GSPH: smoothed particle hydrodynamics for soil and other geomaterials.\n"
                           "Usage: gsph -options_file_yaml case.yaml [options]; gsph with no case runs the default case.\n\n";

/* The default case: $GSPH_EXAMPLES_DIR/default.yaml, else the installed examples beside this
   executable (<prefix>/bin/gsph -> <prefix>/<datadir>/gsph/examples), else the install directory
   configured at build time, else (only for the executable of the build tree) the source tree's. */
static PetscErrorCode FindDefaultCase(char path[], size_t len, PetscBool *found)
{
  std::vector<std::string> candidates;
  const char              *env = getenv("GSPH_EXAMPLES_DIR");
  char                     exe[PETSC_MAX_PATH_LEN];
  const ssize_t            n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  std::string              bindir;

  PetscFunctionBeginUser;
  *found = PETSC_FALSE;
  if (n > 0) {
    exe[n]             = 0;
    const char *slash  = strrchr(exe, '/');
    if (slash) bindir = std::string(exe, (size_t)(slash - exe));
  }
  if (env) candidates.push_back(std::string(env) + "/default.yaml");
  if (!bindir.empty()) candidates.push_back(bindir + "/../" GSPH_INSTALL_DATADIR "/gsph/examples/aluminium_bars2d.yaml");
  candidates.push_back(GSPH_INSTALL_EXAMPLES_DIR "/aluminium_bars2d.yaml");
  if (bindir == GSPH_BUILD_DIR) candidates.push_back(GSPH_SOURCE_EXAMPLES_DIR "/aluminium_bars2d.yaml");
  for (const std::string &c : candidates) {
    if (access(c.c_str(), R_OK) != 0) continue;
    char real[PETSC_MAX_PATH_LEN];
    PetscCall(PetscStrncpy(path, realpath(c.c_str(), real) ? real : c.c_str(), len));
    *found = PETSC_TRUE;
    break;
  }
  PetscFunctionReturn(0);
}

/* The option names of the command line (PETSc's rule: a valid key, then its value unless the next
   argument is a key), and of any -options_file it names: what a case file must not override. */
static PetscErrorCode CommandLineNames(int argc, char **argv, std::set<std::string> &names)
{
  PetscFunctionBeginUser;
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
      PetscCall(PetscOptionsInsertFile(PETSC_COMM_WORLD, o, argv[i + 1], PETSC_FALSE));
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
static PetscErrorCode InsertCase(const char file[], const std::set<std::string> &cmdline)
{
  PetscErrorCode ierr;
  PetscOptions   o;
  PetscInt       n;
  char         **names, **values;

  PetscFunctionBeginUser;
  PetscCheck(file[0], PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "-options_file_yaml: empty file name");
  PetscCheck(access(file, R_OK) == 0, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "-options_file_yaml %s: cannot read the file", file);
  PetscCall(PetscOptionsCreate(&o));
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = PetscOptionsInsertFileYAML(PETSC_COMM_WORLD, o, file, PETSC_TRUE);
  PetscCall(PetscPopErrorHandler());
  if (ierr) PetscCall(PetscOptionsDestroy(&o));
  PetscCheck(!ierr, PETSC_COMM_WORLD, PETSC_ERR_FILE_READ, "-options_file_yaml %s: not a valid YAML options file (PETSc's YAML parser rejected it)", file);
  PetscCall(PetscOptionsLeftGet(o, &n, &names, &values));
  const PetscInt count = n;
  for (PetscInt i = 0; i < n; i++) {
    std::string name = std::string("-") + names[i];
    for (char &c : name) c = (char)tolower((unsigned char)c);
    if (!cmdline.count(name)) PetscCall(PetscOptionsSetValue(NULL, (std::string("-") + names[i]).c_str(), values[i]));
  }
  PetscCall(PetscOptionsLeftRestore(o, &n, &names, &values));
  PetscCall(PetscOptionsDestroy(&o));
  PetscCheck(count > 0, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "-options_file_yaml %s: the file holds no options (an empty case)", file);
  PetscFunctionReturn(0);
}

static PetscErrorCode Run(int argc, char **argv, const std::vector<std::string> &yaml, PetscBool yaml_missing)
{
  SPH       sph;
  PetscBool hasbodies, help = PETSC_FALSE, view = PETSC_FALSE;

  std::set<std::string> cmdline;

  PetscFunctionBeginUser;
  PetscCheck(!yaml_missing, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "-options_file_yaml needs a file name (the case file)");
  PetscCall(CommandLineNames(argc, argv, cmdline));
  std::string lastcase;
  for (const std::string &f : yaml) {
    PetscCall(InsertCase(f.c_str(), cmdline));
    lastcase = f;
  }
  PetscCall(PetscOptionsHasName(NULL, NULL, "-sph_bodies", &hasbodies));
  if (!hasbodies && yaml.empty()) {
    char      file[PETSC_MAX_PATH_LEN];
    PetscBool found;
    PetscCall(FindDefaultCase(file, sizeof(file), &found));
    PetscCheck(found, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "no case given (-options_file_yaml FILE) and the default case examples/aluminium_bars2d.yaml was not found (set GSPH_EXAMPLES_DIR)");
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "gsph: no case given, running the default case %s\n", file));
    PetscCall(InsertCase(file, cmdline));
    lastcase = file;
  }
  if (!lastcase.empty()) {
    /* relative file names in a case (-<body>_file) are also looked for beside the case file */
    PetscBool    set;
    const size_t slash = lastcase.rfind('/');
    PetscCall(PetscOptionsHasName(NULL, NULL, "-sph_case_directory", &set));
    if (!set) PetscCall(PetscOptionsSetValue(NULL, "-sph_case_directory", slash == std::string::npos ? "." : lastcase.substr(0, slash).c_str()));
  }
  {
    PetscBool logview;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-log_view", &logview));
    if (logview) PetscCall(PetscLogDefaultBegin()); /* -log_view given in a case file */
  }
  PetscCall(PetscOptionsHasHelp(NULL, &help));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-sph_view", &view, NULL));
  PetscCall(SPHOptionsRegister("-sph_view"));
  PetscCall(SPHOptionsRegister("-gsph_traceback"));
  PetscCall(SPHCreate(PETSC_COMM_WORLD, &sph));
  PetscCall(SPHSetFromOptions(sph));
  if (!help) {
    PetscCall(SPHSetUp(sph));
    if (view) PetscCall(SPHView(sph, NULL));
    PetscCall(SPHSolve(sph));
  }
  PetscCall(SPHDestroy(&sph));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr;
  PetscBool      traceback = PETSC_FALSE, yaml_missing = PETSC_FALSE;
  std::vector<std::string> yaml;
  std::vector<char *>      args;

  /* take the case files out of the command line: they are read after the error handler is set */
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "-options_file_yaml")) {
      if (i + 1 < argc) yaml.push_back(argv[++i]);
      else yaml_missing = PETSC_TRUE; /* reported once the one-line handler is in place */
      continue;
    }
    args.push_back(argv[i]);
  }
  argc = (int)args.size();
  args.push_back(NULL);
  argv = args.data();
  ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  ierr = PetscOptionsGetBool(NULL, NULL, "-gsph_traceback", &traceback, NULL);
  if (!traceback) ierr = PetscPushErrorHandler(SPHErrorHandlerOneLine, NULL);
  if (!ierr) ierr = Run(argc, argv, yaml, yaml_missing);
  if (!traceback) PetscPopErrorHandler();
  PetscErrorCode fierr = PetscFinalize();
  return (ierr || fierr) ? 1 : 0;
}

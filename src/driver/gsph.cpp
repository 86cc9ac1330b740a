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
#include "launch.h"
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

static PetscErrorCode Solve(SPH sph, PetscBool help, PetscBool view)
{
  PetscFunctionBeginUser;
  PetscCall(SPHSetFromOptions(sph));
  if (!help) {
    PetscBool fos = PETSC_FALSE;
    PetscCall(PetscOptionsGetBool(NULL, NULL, "-sph_fos", &fos, NULL));
    if (fos) PetscCall(SPHSolveFactorOfSafety(sph)); /* trials, then the case at the failing end of the bracket */
    else {
      PetscCall(SPHSetUp(sph));
      if (view) PetscCall(SPHView(sph, NULL));
      PetscCall(SPHSolve(sph));
    }
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Run(int argc, char **argv, const std::vector<std::string> &yaml, PetscBool yaml_missing)
{
  PetscErrorCode ierr;
  SPH       sph;
  PetscBool hasbodies, help = PETSC_FALSE, view = PETSC_FALSE;

  PetscFunctionBeginUser;
  PetscCheck(!yaml_missing, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "-options_file_yaml needs a file name (the case file)");
  std::string lastcase;
  for (const std::string &f : yaml) {
    PetscCall(SPHOptionsInsertCase(PETSC_COMM_WORLD, f.c_str(), argc, argv));
    lastcase = f;
  }
  PetscCall(PetscOptionsHasName(NULL, NULL, "-sph_bodies", &hasbodies));
  if (!hasbodies && yaml.empty()) {
    char      file[PETSC_MAX_PATH_LEN];
    PetscBool found;
    PetscCall(FindDefaultCase(file, sizeof(file), &found));
    PetscCheck(found, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "no case given (-options_file_yaml FILE) and the default case examples/aluminium_bars2d.yaml was not found (set GSPH_EXAMPLES_DIR)");
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "gsph: no case given, running the default case %s\n", file));
    PetscCall(SPHOptionsInsertCase(PETSC_COMM_WORLD, file, argc, argv));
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
  ierr = Solve(sph, help, view);
  if (ierr) {
    /* the error is reported (one line); free what was made without a second report */
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    (void)SPHDestroy(&sph);
    PetscCall(PetscPopErrorHandler());
    return ierr;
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
  GSPHMPIDefaults();
  ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  ierr = PetscOptionsGetBool(NULL, NULL, "-gsph_traceback", &traceback, NULL);
  if (!traceback) ierr = PetscPushErrorHandler(SPHErrorHandlerOneLine, NULL);
  if (!ierr) ierr = Run(argc, argv, yaml, yaml_missing);
  if (!traceback) PetscPopErrorHandler();
  PetscErrorCode fierr = PetscFinalize();
  return (ierr || fierr) ? 1 : 0;
}

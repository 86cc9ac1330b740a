/*
   The registry of refinement patterns (include/gsphrefine.h). Built-in:
     lattice (2D)        4 daughters at (+-1/2, +-1/2) eps d_ref: a square of side eps d_ref (the seed)
     lattice (3D)        8 daughters at (+-1/2, +-1/2, +-1/2) eps d_ref: a cube of side eps d_ref
     hexagonal (2D)      a daughter at the centre and 6 at distance eps d_ref, 60 degrees apart
                         (neighbouring daughters eps d_ref apart; the pattern of Feldman & Bonet 2007
                         and Vacondio et al. 2013 with equal masses)
     lattice_centre (3D) the cube of 8 and a daughter at the centre
   Lattice patterns have lambda = 1/M, a power of two, so m_d = m_p lambda is exact and the
   daughters' masses sum to the mother's exactly; the others get lambda = 1/M to round-off.
*/
#include <gsphrefine.h>
#include <petscmath.h>
#include <cmath>
#include <cstring>
#include <vector>

namespace {
std::vector<SPHRefinePattern> &Registry()
{
  static std::vector<SPHRefinePattern> reg;
  if (reg.empty()) {
    SPHRefinePattern p;
    /* 2D lattice */
    std::memset(&p, 0, sizeof(p));
    std::strcpy(p.name, "lattice");
    p.dim = 2;
    p.M   = 4;
    for (PetscInt d = 0; d < 4; d++) {
      p.offset[d][0] = (d & 1) ? 0.5 : -0.5;
      p.offset[d][1] = (d & 2) ? 0.5 : -0.5;
      p.lambda[d]    = 0.25;
    }
    reg.push_back(p);
    /* 3D lattice */
    std::memset(&p, 0, sizeof(p));
    std::strcpy(p.name, "lattice");
    p.dim = 3;
    p.M   = 8;
    for (PetscInt d = 0; d < 8; d++) {
      for (PetscInt k = 0; k < 3; k++) p.offset[d][k] = (d >> k & 1) ? 0.5 : -0.5;
      p.lambda[d] = 0.125;
    }
    reg.push_back(p);
    /* 2D hexagonal with a centre daughter */
    std::memset(&p, 0, sizeof(p));
    std::strcpy(p.name, "hexagonal");
    p.dim = 2;
    p.M   = 7;
    for (PetscInt d = 1; d < 7; d++) {
      const double a = PETSC_PI / 3.0 * (double)(d - 1);
      p.offset[d][0] = std::cos(a);
      p.offset[d][1] = std::sin(a);
    }
    for (PetscInt d = 0; d < 7; d++) p.lambda[d] = 1.0 / 7.0;
    reg.push_back(p);
    /* 3D cube with a centre daughter */
    std::memset(&p, 0, sizeof(p));
    std::strcpy(p.name, "lattice_centre");
    p.dim = 3;
    p.M   = 9;
    for (PetscInt d = 1; d < 9; d++)
      for (PetscInt k = 0; k < 3; k++) p.offset[d][k] = ((d - 1) >> k & 1) ? 0.5 : -0.5;
    for (PetscInt d = 0; d < 9; d++) p.lambda[d] = 1.0 / 9.0;
    reg.push_back(p);
  }
  return reg;
}
} // namespace

PetscErrorCode SPHRefinePatternRegister(const SPHRefinePattern *p)
{
  PetscReal sum = 0;

  PetscFunctionBegin;
  PetscCheck(p && (p->dim == 2 || p->dim == 3), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SPHRefinePatternRegister: dimension must be 2 or 3");
  PetscCheck(p->M >= 1 && p->M <= SPH_REFINE_MAX_DAUGHTERS, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefinePatternRegister %s: %" PetscInt_FMT " daughters, at most %d", p->name, p->M, SPH_REFINE_MAX_DAUGHTERS);
  PetscCheck(p->name[0] && std::strlen(p->name) < sizeof(p->name), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SPHRefinePatternRegister: a pattern needs a name");
  for (PetscInt d = 0; d < p->M; d++) {
    PetscCheck(p->lambda[d] > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefinePatternRegister %s: mass fraction %" PetscInt_FMT " is %g, not positive", p->name, d, (double)p->lambda[d]);
    sum += p->lambda[d];
  }
  PetscCheck(PetscAbsReal(sum - 1) < 1e-12, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SPHRefinePatternRegister %s: the mass fractions sum to %.17g, not 1", p->name, (double)sum);
  for (auto &q : Registry())
    if (q.dim == p->dim && !std::strcmp(q.name, p->name)) {
      q = *p;
      PetscFunctionReturn(0);
    }
  Registry().push_back(*p);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefinePatternGet(const char name[], PetscInt dim, const SPHRefinePattern **p)
{
  PetscFunctionBegin;
  *p = NULL;
  for (const auto &q : Registry())
    if (q.dim == dim && !std::strcmp(q.name, name)) *p = &q;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRefinePatternGetNames(PetscInt dim, PetscInt *n, const char *const **names)
{
  static std::vector<const char *> list[4];

  PetscFunctionBegin;
  PetscCheck(dim == 2 || dim == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SPHRefinePatternGetNames: dimension must be 2 or 3");
  list[dim].clear();
  for (const auto &q : Registry())
    if (q.dim == dim) list[dim].push_back(q.name);
  *n     = (PetscInt)list[dim].size();
  *names = list[dim].data();
  PetscFunctionReturn(0);
}

PetscReal SPHRefinePatternDaughterSpacing(const SPHRefinePattern *p, PetscReal dref)
{
  if (p->M == 4 && p->dim == 2) return 0.5 * dref;
  if (p->M == 8 && p->dim == 3) return 0.5 * dref;
  return dref * PetscPowReal((PetscReal)p->M, -1.0 / (PetscReal)p->dim);
}

/*
   Rigid walls that move, and the force the material exerts on every wall body.

   Motion (options of a wall body <w>, -help lists them with their units). A wall body moves as one
   rigid body: its reference point c (-<w>_rotation_centre, default the centre of its bounds)
   translates with the velocity V(t) and the body turns about the axis a through c (2D: z;
   3D: -<w>_rotation_axis) with the angular velocity omega(t):
     -<w>_motion constant   V = -<w>_velocity, omega = -<w>_angular_velocity (the default)
     -<w>_motion ramp       both rise linearly from 0 to those values over -<w>_motion_ramp_time
     -<w>_motion table      piecewise linear in t from the rows "t v_1 .. v_dim omega" of the file
                            -<w>_motion_table (held at the first row before it, at the last after)
   Writing C(t) = int_0^t V and Theta(t) = int_0^t omega (exact integrals of these piecewise linear
   laws), a wall particle is carried from t1 to t2 by the rigid map
     x(t2) = c(t2) + R(Theta(t2) - Theta(t1)) (x(t1) - c(t1)),   c(t) = c(0) + C(t),
     v(t2) = V(t2) + omega(t2) a x (x(t2) - c(t2)),
   with R the rotation about a (Rodrigues). The Verlet step (src/sph/verlet.cpp) places the moving
   walls at t + dt/2 and t + dt, the times at which it drifts the other particles, so the walls
   follow their prescribed motion exactly (to round-off) whatever the step. A wall with a constant
   translation and no rotation keeps the drift x += dt v of every other particle (exact for it, and
   the bits of release 0.1). The wall's particles carry their own velocity, which the boundary
   condition reads (src/boundary/wall.cpp: no-slip 2 v_w - v~, free-slip mirror about v_w).

   Reaction. The force on wall body b is minus what its particles' pair terms do to the rest:
     F_b = - sum_{i not wall} m_i sum_{j in b} a_ij,
     M_b = - sum_{i not wall} sum_{j in b} (x_j - c_b) x m_i a_ij,
   with a_ij the pair's contribution to dv_i/dt in the momentum equation (pressure or stress,
   artificial viscosity and artificial stress; gravity and damping are not pair terms). The pair
   terms are antisymmetric, so this is Newton's third law for the dummy particles, which are never
   kicked. Each owned particle sums its own wall pairs in the kick (a pass of the pair traversal,
   src/sph/rates.cpp) into a row of its own; the rows are summed in particle order and over the
   ranks, so 1 and 2 threads give the same bits and any number of ranks the same values to round-off.
   The force is that of the step's kick (the Verlet step's at t + dt/2; an RK step's last stage).
   It is kept every step (the summary's "bodies"), written every -sph_force_interval steps to
   <output_dir>/body_forces.csv, and returned by SPHGetBodyForce.
*/
#include "../sph/sphimpl.h"
#include "../io/io.h"
#include <Eigen/Dense>
#include <algorithm>
#include <omp.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

static const char *const SPHMotionTypes[] = {"constant", "ramp", "table", "free", "SPHMotionType", "SPH_MOTION_", NULL};
enum { SPH_MOTION_CONSTANT = 0, SPH_MOTION_RAMP, SPH_MOTION_TABLE, SPH_MOTION_FREE };

struct SPHRigidBody_Private {
  PetscInt               type = SPH_MOTION_CONSTANT;
  PetscBool              rigid = PETSC_FALSE;    /* placed by the rigid map (else: drifted with v, or at rest) */
  PetscReal              V[3] = {0, 0, 0}, omega = 0, axis[3] = {0, 0, 1}, c0[3] = {0, 0, 0}, ramp = 0;
  PetscBool              centre_set = PETSC_FALSE;
  std::vector<PetscReal> table;                  /* rows of ncol values: t, v(dim), omega */
  PetscInt               ncol = 0;
  std::string            table_file;
  /* free motion (-<w>_motion free): Newton-Euler for the body's mass and inertia about c */
  PetscReal              mass = -1, body_density = -1, inertia[6] = {-1, 0, 0, 0, 0, 0}; /* 2D: I_zz; 3D: Ixx Iyy Izz Ixy Iyz Ixz (world axes at t = 0) */
  PetscReal              load[3] = {0, 0, 0};    /* an applied force besides gravity [N] */
  PetscBool              fixdof[4] = {PETSC_FALSE, PETSC_FALSE, PETSC_FALSE, PETSC_FALSE}; /* x, y, z, rotation held */
  PetscReal              c[3] = {0, 0, 0}, Vf[3] = {0, 0, 0}, w[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0}; /* state: centre, velocity, angular velocity, orientation (2D: q[0] the angle; 3D: a unit quaternion) */
  PetscReal              Ib[6] = {0, 0, 0, 0, 0, 0}; /* 3D: the inertia in the body frame (the world's at t = 0) */
};

struct SPHRigid_Private {
  std::vector<SPHRigidBody_Private> body;  /* per body (walls only are used) */
  std::vector<PetscInt>             walls; /* wall slot -> body */
  std::vector<std::vector<SPHWallReaction_Private>> Rw; /* per thread: the kick's particle reactions */
  std::vector<PetscReal>            cref;  /* slots x 3: the reference points at the force's time */
  std::vector<PetscReal>            force; /* slots x 6: F(3), M(3) of the last kick */
  PetscReal                         tforce = 0;
  PetscBool                         have_force = PETSC_FALSE;
  std::vector<PetscReal>            hist;  /* per step: t, then slots x 6 */
  PetscInt                          csv_interval = 0;
  PetscBool                         csv_started = PETSC_FALSE;
  PetscBool                         restored = PETSC_FALSE; /* the free bodies' state came from a checkpoint */
};

static SPHRigid_Private *Rigid(SPH sph)
{
  if (!sph->rigid) sph->rigid = new SPHRigid_Private();
  return sph->rigid;
}

void SPHRigidDestroy_Private(SPH sph)
{
  delete sph->rigid;
  sph->rigid = NULL;
}

/* ---------------------------------------------------------------- kinematics */

/* Column c of a motion table at time t: piecewise linear through its rows, held at the first row
   before them and at the last after. */
static PetscReal TableValue(const SPHRigidBody_Private &m, PetscInt c, PetscReal t)
{
  const PetscInt   nc = m.ncol, nr = (PetscInt)(m.table.size() / nc);
  const PetscReal *T  = m.table.data();
  if (t <= T[0]) return T[c];
  if (t >= T[(nr - 1) * nc]) return T[(nr - 1) * nc + c];
  PetscInt k = 0;
  while (T[(k + 1) * nc] <= t) k++;
  const PetscReal *a = T + k * nc, *b = a + nc;
  return a[c] + (t - a[0]) / (b[0] - a[0]) * (b[c] - a[c]);
}

/* V(t) and omega(t) of a motion law; their integrals C(t) and Theta(t) from 0. */
static void MotionVelocity(const SPHRigidBody_Private &m, PetscInt dim, PetscReal t, PetscReal V[3], PetscReal *w)
{
  for (PetscInt d = 0; d < 3; d++) V[d] = 0;
  if (m.type == SPH_MOTION_CONSTANT) {
    for (PetscInt d = 0; d < dim; d++) V[d] = m.V[d];
    *w = m.omega;
  } else if (m.type == SPH_MOTION_RAMP) {
    const PetscReal s = t >= m.ramp ? 1.0 : PetscMax(t, 0.0) / m.ramp;
    for (PetscInt d = 0; d < dim; d++) V[d] = s * m.V[d];
    *w = s * m.omega;
  } else {
    for (PetscInt d = 0; d < dim; d++) V[d] = TableValue(m, 1 + d, t);
    *w = TableValue(m, 1 + dim, t);
  }
}

/* int_0^t of a table's column c (piecewise linear, constant outside its rows): exact. */
static PetscReal TableIntegral(const SPHRigidBody_Private &m, PetscInt c, PetscReal t)
{
  const PetscInt   nc = m.ncol, nr = (PetscInt)(m.table.size() / nc);
  const PetscReal *T  = m.table.data();
  /* the integral over [0, t] split at the rows: a trapezoid on each piece is exact */
  PetscReal sum = 0, lo = 0;
  for (PetscInt k = 0; k <= nr && lo < t; k++) {
    const PetscReal hi = k < nr ? PetscMin(PetscMax(T[k * nc], lo), t) : t;
    if (hi > lo) sum += 0.5 * (hi - lo) * (TableValue(m, c, lo) + TableValue(m, c, hi));
    lo = PetscMax(lo, hi);
  }
  return sum;
}

static void MotionDisplacement(const SPHRigidBody_Private &m, PetscInt dim, PetscReal t, PetscReal C[3], PetscReal *theta)
{
  for (PetscInt d = 0; d < 3; d++) C[d] = 0;
  t = PetscMax(t, 0.0);
  if (m.type == SPH_MOTION_CONSTANT) {
    for (PetscInt d = 0; d < dim; d++) C[d] = m.V[d] * t;
    *theta = m.omega * t;
  } else if (m.type == SPH_MOTION_RAMP) {
    const PetscReal s = t <= m.ramp ? 0.5 * t * t / m.ramp : 0.5 * m.ramp + (t - m.ramp);
    for (PetscInt d = 0; d < dim; d++) C[d] = m.V[d] * s;
    *theta = m.omega * s;
  } else {
    for (PetscInt d = 0; d < dim; d++) C[d] = TableIntegral(m, 1 + d, t);
    *theta = TableIntegral(m, 1 + dim, t);
  }
}

/* y = R(theta) r about the unit axis a (2D: z). */
static void Rotate(PetscInt dim, const PetscReal a[3], PetscReal theta, const PetscReal r[3], PetscReal y[3])
{
  const PetscReal cs = PetscCosReal(theta), sn = PetscSinReal(theta);
  if (dim == 2) {
    y[0] = cs * r[0] - sn * r[1];
    y[1] = sn * r[0] + cs * r[1];
    y[2] = 0;
    return;
  }
  const PetscReal ar = a[0] * r[0] + a[1] * r[1] + a[2] * r[2];
  const PetscReal ax[3] = {a[1] * r[2] - a[2] * r[1], a[2] * r[0] - a[0] * r[2], a[0] * r[1] - a[1] * r[0]};
  for (PetscInt d = 0; d < 3; d++) y[d] = r[d] * cs + ax[d] * sn + a[d] * ar * (1 - cs);
}

static void Cross(const PetscReal a[3], const PetscReal b[3], PetscReal c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* The reference point of body b at time t. */
static void Centre(SPH sph, PetscInt b, PetscReal t, PetscReal c[3])
{
  const SPHRigidBody_Private &m = sph->rigid->body[b];
  PetscReal                   C[3], th;
  if (m.type == SPH_MOTION_FREE) {
    for (PetscInt d = 0; d < 3; d++) c[d] = m.c[d];
    return;
  }
  MotionDisplacement(m, sph->dim, t, C, &th);
  for (PetscInt d = 0; d < 3; d++) c[d] = m.c0[d] + C[d];
}

/* ---------------------------------------------------------------- options */

/* A motion table: rows of dim + 2 numbers (t, v_1..v_dim, omega), '#' comments, commas or blanks,
   times strictly increasing, at least two rows. */
static PetscErrorCode ReadTable(SPH sph, const SPHBody *b, SPHRigidBody_Private &m)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sph);
  const PetscInt nc   = sph->dim + 2;
  std::string    path;

  PetscFunctionBegin;
  PetscCall(SPHBodyResolveFile_Private(sph, b, "motion_table", m.table_file.c_str(), path));
  std::ifstream in(path);
  PetscCheck(in, comm, PETSC_ERR_FILE_OPEN, "body %s: -%smotion_table %s: cannot open the file", b->name, b->prefix, m.table_file.c_str());
  std::string line;
  PetscInt    lineno = 0, header = 0;
  m.table.clear();
  while (std::getline(in, line)) {
    lineno++;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    for (char &ch : line)
      if (ch == ',' || ch == ';' || ch == '\t' || ch == '\r') ch = ' ';
    std::istringstream ss(line);
    std::vector<PetscReal> row;
    std::string            tok;
    PetscBool              numeric = PETSC_TRUE;
    while (ss >> tok) {
      char  *end = NULL;
      double v   = strtod(tok.c_str(), &end);
      if (!end || *end) numeric = PETSC_FALSE;
      row.push_back((PetscReal)v);
    }
    if (row.empty()) continue;
    if (!numeric && m.table.empty() && !header) { /* one header line of column names */
      header = 1;
      continue;
    }
    PetscCheck(numeric, comm, PETSC_ERR_FILE_UNEXPECTED, "body %s: -%smotion_table %s, line %" PetscInt_FMT ": not a row of numbers", b->name, b->prefix, m.table_file.c_str(), lineno);
    PetscCheck((PetscInt)row.size() == nc, comm, PETSC_ERR_FILE_UNEXPECTED, "body %s: -%smotion_table %s, line %" PetscInt_FMT ": %d values, expected %" PetscInt_FMT " (t, the %" PetscInt_FMT " velocity components [m/s], the angular velocity [rad/s])", b->name, b->prefix, m.table_file.c_str(), lineno, (int)row.size(), nc, sph->dim);
    for (PetscReal v : row) PetscCheck(std::isfinite(v), comm, PETSC_ERR_FILE_UNEXPECTED, "body %s: -%smotion_table %s, line %" PetscInt_FMT ": a value is not finite", b->name, b->prefix, m.table_file.c_str(), lineno);
    if (!m.table.empty()) PetscCheck(row[0] > m.table[m.table.size() - nc], comm, PETSC_ERR_FILE_UNEXPECTED, "body %s: -%smotion_table %s, line %" PetscInt_FMT ": time %g is not after the previous row's %g (the rows must be sorted by time, strictly increasing)", b->name, b->prefix, m.table_file.c_str(), lineno, (double)row[0], (double)m.table[m.table.size() - nc]);
    m.table.insert(m.table.end(), row.begin(), row.end());
  }
  PetscCheck((PetscInt)m.table.size() >= 2 * nc, comm, PETSC_ERR_FILE_UNEXPECTED, "body %s: -%smotion_table %s has %d row(s): a piecewise-linear motion needs at least 2", b->name, b->prefix, m.table_file.c_str(), (int)(m.table.size() / nc));
  m.ncol = nc;
  PetscFunctionReturn(0);
}

PetscErrorCode SPHRigidBodySetFromOptions_Private(SPH sph, SPHBody *b, PetscInt index)
{
  MPI_Comm              comm = PetscObjectComm((PetscObject)sph);
  SPHRigid_Private     *rg   = Rigid(sph);
  PetscInt              n;
  PetscBool             set, vset = PETSC_FALSE;
  char                  file[PETSC_MAX_PATH_LEN] = "";

  PetscFunctionBegin;
  if ((PetscInt)rg->body.size() < sph->nbodies) rg->body.resize(sph->nbodies);
  SPHRigidBody_Private &m = rg->body[index];
  m                       = SPHRigidBody_Private();
  for (PetscInt d = 0; d < 3; d++) {
    m.V[d] = b->velocity[d];
    if (b->velocity[d] != 0) vset = PETSC_TRUE;
  }
  PetscOptionsBegin(comm, b->prefix, "Wall body: rigid motion", "SPH");
  PetscCall(PetscOptionsEList("-motion", "Prescribed rigid motion of the wall: constant (-velocity and -angular_velocity), ramp (both rising linearly from 0 over -motion_ramp_time) table (-motion_table) or free (moved by the material, gravity and -load: -mass, -inertia)", "None", SPHMotionTypes, 4, SPHMotionTypes[m.type], &m.type, NULL));
  PetscCall(PetscOptionsReal("-angular_velocity", "Angular velocity of the wall about its rotation axis through -rotation_centre [rad/s] (counter-clockwise in 2D)", "None", m.omega, &m.omega, NULL));
  PetscCheck(std::isfinite(m.omega), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sangular_velocity %g is not finite", b->name, b->prefix, (double)m.omega);
  n = sph->dim;
  PetscCall(PetscOptionsRealArray("-rotation_centre", "Reference point of the wall's rigid motion: it moves with the wall's velocity, the wall turns about it, and the moment of the summary is taken about it [m] (default: the centre of the wall's bounds)", "None", m.c0, &n, &m.centre_set));
  PetscCheck(!m.centre_set || n == sph->dim, comm, PETSC_ERR_ARG_SIZ, "body %s: -%srotation_centre takes %" PetscInt_FMT " values, got %" PetscInt_FMT, b->name, b->prefix, sph->dim, n);
  if (sph->dim == 3) {
    PetscReal a[3] = {0, 0, 1}, nn;
    n              = 3;
    PetscCall(PetscOptionsRealArray("-rotation_axis", "Direction of the wall's rotation axis (3D; normalised) [-] (default: z)", "None", a, &n, &set));
    PetscCheck(!set || n == 3, comm, PETSC_ERR_ARG_SIZ, "body %s: -%srotation_axis takes 3 values, got %" PetscInt_FMT, b->name, b->prefix, n);
    nn = PetscSqrtReal(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    PetscCheck(nn > 0 && std::isfinite(nn), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%srotation_axis (%g, %g, %g) is not a direction", b->name, b->prefix, (double)a[0], (double)a[1], (double)a[2]);
    for (PetscInt d = 0; d < 3; d++) m.axis[d] = a[d] / nn;
  }
  PetscCall(PetscOptionsReal("-motion_ramp_time", "-motion ramp: time over which the velocity and angular velocity rise linearly from 0 to -velocity and -angular_velocity [s] (0: none, with another -motion)", "None", m.ramp, &m.ramp, &set));
  PetscCheck(!set || m.ramp == 0 || m.type == SPH_MOTION_RAMP, comm, PETSC_ERR_ARG_INCOMP, "body %s: -%smotion_ramp_time is given but -%smotion is %s, not ramp", b->name, b->prefix, b->prefix, SPHMotionTypes[m.type]);
  if (m.type == SPH_MOTION_RAMP) PetscCheck(m.ramp > 0 && std::isfinite(m.ramp), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%smotion ramp needs -%smotion_ramp_time > 0 (s), got %g", b->name, b->prefix, b->prefix, (double)m.ramp);
  PetscCall(PetscOptionsString("-motion_table", "-motion table: file of rows t [s], the velocity components [m/s], the angular velocity [rad/s]; piecewise linear in t, held at the first and last rows outside them", "None", file, file, sizeof(file), &set));
  PetscCheck(!set || m.type == SPH_MOTION_TABLE, comm, PETSC_ERR_ARG_INCOMP, "body %s: -%smotion_table is given but -%smotion is %s, not table", b->name, b->prefix, b->prefix, SPHMotionTypes[m.type]);
  if (m.type == SPH_MOTION_FREE) {
    PetscBool mset, dset, iset;
    PetscInt  ni = sph->dim == 2 ? 1 : 6, nl = sph->dim;
    char     *dof[4] = {NULL, NULL, NULL, NULL};
    PetscInt  ndof = 4;
    PetscCall(PetscOptionsReal("-mass", "-motion free: the body's mass [kg; kg/m in 2D] (default: -body_density times its particles' volume)", "None", m.mass, &m.mass, &mset));
    PetscCall(PetscOptionsReal("-body_density", "-motion free: the body's density, for its mass and inertia from its particles [kg/m^3]", "None", m.body_density, &m.body_density, &dset));
    PetscCall(PetscOptionsRealArray("-inertia", "-motion free: moment of inertia about -rotation_centre [kg m^2; per m in 2D: I_zz]; 3D: Ixx,Iyy,Izz,Ixy,Iyz,Ixz (default: from the particles and -body_density)", "None", m.inertia, &ni, &iset));
    PetscCheck(!iset || ni == (sph->dim == 2 ? 1 : 6), comm, PETSC_ERR_ARG_SIZ, "body %s: -%sinertia takes %d values in %" PetscInt_FMT "D, got %" PetscInt_FMT, b->name, b->prefix, sph->dim == 2 ? 1 : 6, sph->dim, ni);
    PetscCall(PetscOptionsRealArray("-load", "-motion free: a constant force applied to the body besides gravity and the material's [N; N/m in 2D]", "None", m.load, &nl, &set));
    PetscCheck(!set || nl == sph->dim, comm, PETSC_ERR_ARG_SIZ, "body %s: -%sload takes %" PetscInt_FMT " values, got %" PetscInt_FMT, b->name, b->prefix, sph->dim, nl);
    PetscCall(PetscOptionsStringArray("-constrain", "-motion free: degrees of freedom held at their initial velocity, any of x, y, z, rotation (e.g. y free only: x,rotation)", "None", dof, &ndof, &set));
    for (PetscInt k = 0; k < ndof; k++) {
      static const char *names[4] = {"x", "y", "z", "rotation"};
      PetscInt           which    = -1;
      for (PetscInt d = 0; d < 4; d++)
        if (!strcmp(dof[k], names[d]) && (d < sph->dim || d == 3)) which = d;
      PetscCheck(which >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sconstrain %s is not one of %s, rotation", b->name, b->prefix, dof[k], sph->dim == 2 ? "x, y" : "x, y, z");
      m.fixdof[which] = PETSC_TRUE;
      PetscCall(PetscFree(dof[k]));
    }
    PetscCheck(!mset || (m.mass > 0 && std::isfinite(m.mass)), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%smass %g must be > 0", b->name, b->prefix, (double)m.mass);
    PetscCheck(!dset || (m.body_density > 0 && std::isfinite(m.body_density)), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sbody_density %g must be > 0", b->name, b->prefix, (double)m.body_density);
    PetscCheck(mset || dset, comm, PETSC_ERR_ARG_WRONG, "body %s: -%smotion free needs -%smass or -%sbody_density", b->name, b->prefix, b->prefix, b->prefix);
    if (iset) {
      if (sph->dim == 2) PetscCheck(m.inertia[0] > 0 && std::isfinite(m.inertia[0]), comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sinertia %g must be > 0", b->name, b->prefix, (double)m.inertia[0]);
      else {
        Eigen::Matrix3d I;
        I << m.inertia[0], m.inertia[3], m.inertia[5], m.inertia[3], m.inertia[1], m.inertia[4], m.inertia[5], m.inertia[4], m.inertia[2];
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
        PetscCheck(I.allFinite() && es.eigenvalues().minCoeff() > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sinertia is not positive definite (eigenvalues %g, %g, %g)", b->name, b->prefix, (double)es.eigenvalues()(0), (double)es.eigenvalues()(1), (double)es.eigenvalues()(2));
      }
    } else {
      PetscCheck(dset, comm, PETSC_ERR_ARG_WRONG, "body %s: -%smotion free needs -%sinertia, or -%sbody_density to compute it from the particles", b->name, b->prefix, b->prefix, b->prefix);
      m.inertia[0] = -1; /* computed at set-up */
    }
  }
  PetscOptionsEnd();
  if (m.type == SPH_MOTION_TABLE) {
    PetscCheck(file[0], comm, PETSC_ERR_ARG_WRONG, "body %s: -%smotion table needs -%smotion_table <file> (rows t, v_1..v_%" PetscInt_FMT ", omega)", b->name, b->prefix, b->prefix, sph->dim);
    PetscCheck(!vset && m.omega == 0, comm, PETSC_ERR_ARG_INCOMP, "body %s: -%smotion table takes the velocity from -%smotion_table; leave out -%svelocity and -%sangular_velocity", b->name, b->prefix, b->prefix, b->prefix, b->prefix);
    m.table_file = file;
    PetscCall(ReadTable(sph, b, m));
  }
  m.rigid = (PetscBool)(m.type != SPH_MOTION_CONSTANT || m.omega != 0);
  b->p.rigid = m.rigid;
  if (m.type == SPH_MOTION_FREE) { /* the initial velocities; the centre, mass and inertia at set-up */
    if (sph->dim == 2) m.q[0] = 0; /* the angle */
    for (PetscInt d = 0; d < 3; d++) {
      m.Vf[d] = d < sph->dim ? b->velocity[d] : 0.0;
      m.w[d] = sph->dim == 2 ? (d == 2 ? m.omega : 0.0) : m.omega * m.axis[d];
    }
  } else if (m.rigid) { /* the initial velocity is the law's at t = 0 (set-up places the walls) */
    PetscReal V[3], w;
    MotionVelocity(m, sph->dim, 0, V, &w);
    for (PetscInt d = 0; d < 3; d++) b->velocity[d] = V[d];
  }
  PetscFunctionReturn(0);
}

/* Whether wall body b can turn: an angular velocity, one in its motion table, or free motion with
   the rotation not held. */
PetscBool SPHRigidTurns_Private(SPH sph, PetscInt b)
{
  if (!sph->rigid || b >= (PetscInt)sph->rigid->body.size()) return PETSC_FALSE;
  const SPHRigidBody_Private &m = sph->rigid->body[b];
  if (m.type == SPH_MOTION_FREE) return m.fixdof[3] ? PETSC_FALSE : PETSC_TRUE;
  if (m.type == SPH_MOTION_TABLE) {
    for (size_t r = 0; m.ncol > 0 && r + (size_t)m.ncol <= m.table.size(); r += (size_t)m.ncol)
      if (m.table[r + (size_t)m.ncol - 1] != 0) return PETSC_TRUE;
    return PETSC_FALSE;
  }
  return m.omega != 0 ? PETSC_TRUE : PETSC_FALSE;
}

PetscErrorCode SPHRigidSetFromOptions_Private(SPH sph, PetscOptionItems *PetscOptionsObject)
{
  SPHRigid_Private *rg = Rigid(sph);
  PetscBool         set;

  PetscFunctionBegin;
  PetscCall(PetscOptionsInt("-sph_force_interval", "Steps between rows of <output_dir>/body_forces.csv, the force and moment of the material on every wall body (0: none)", "None", rg->csv_interval, &rg->csv_interval, &set));
  PetscCheck(rg->csv_interval >= 0, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "-sph_force_interval %" PetscInt_FMT " must be >= 0 (steps; 0: no file)", rg->csv_interval);
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------- set-up and placement */

/* A free body's centre (its particles' centroid unless -rotation_centre), mass and inertia (from its
   particles and -body_density unless given): sums over the owned particles, then over the ranks. */
static PetscErrorCode FreeBodiesSetUp(SPH sph)
{
  SPHRigid_Private *rg  = sph->rigid;
  const PetscInt    dim = sph->dim, bs = sph->bs;
  MPI_Comm          comm = PetscObjectComm((PetscObject)sph);
  PetscInt          n, *body;
  PetscReal        *state;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    SPHRigidBody_Private &m = rg->body[b];
    if (m.type != SPH_MOTION_FREE) continue;
    const SPHBody *bd  = &sph->bodies[b];
    PetscReal      vol = 1, loc[4] = {0, 0, 0, 0}, glob[4];
    for (PetscInt d = 0; d < dim; d++) vol *= bd->dp;
    for (PetscInt p = 0; p < n; p++)
      if (body[p] == b) {
        loc[3] += 1;
        for (PetscInt d = 0; d < dim; d++) loc[d] += state[(size_t)p * bs + d];
      }
    PetscCall(MPIU_Allreduce(loc, glob, 4, MPIU_REAL, MPIU_SUM, comm));
    if (!m.centre_set)
      for (PetscInt d = 0; d < 3; d++) m.c0[d] = d < dim ? glob[d] / glob[3] : 0.0;
    for (PetscInt d = 0; d < 3; d++) m.c[d] = m.c0[d];
    if (!(m.mass > 0)) m.mass = m.body_density * vol * glob[3];
    if (m.inertia[0] > 0)
      for (PetscInt k = 0; k < 6; k++) m.Ib[k] = m.inertia[k];
    else { /* sum of (rho_b dp^dim) (|r|^2 I - r r) over the particles */
      PetscReal li[6] = {0, 0, 0, 0, 0, 0}, gi[6];
      const PetscReal mp = m.body_density * vol;
      for (PetscInt p = 0; p < n; p++)
        if (body[p] == b) {
          PetscReal r[3] = {0, 0, 0};
          for (PetscInt d = 0; d < dim; d++) r[d] = state[(size_t)p * bs + d] - m.c[d];
          const PetscReal r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
          li[0] += mp * (r2 - r[0] * r[0]);
          li[1] += mp * (r2 - r[1] * r[1]);
          li[2] += mp * (r2 - r[2] * r[2]);
          li[3] -= mp * r[0] * r[1];
          li[4] -= mp * r[1] * r[2];
          li[5] -= mp * r[0] * r[2];
        }
      PetscCall(MPIU_Allreduce(li, gi, 6, MPIU_REAL, MPIU_SUM, comm));
      if (dim == 2) {
        m.Ib[0] = gi[2]; /* I_zz */
        for (PetscInt k = 1; k < 6; k++) m.Ib[k] = 0;
      } else
        for (PetscInt k = 0; k < 6; k++) m.Ib[k] = gi[k];
    }
    PetscCheck(m.mass > 0 && m.Ib[0] > 0, comm, PETSC_ERR_ARG_WRONG, "body %s: -%smotion free: its mass %g and inertia %g must be > 0", bd->name, bd->prefix, (double)m.mass, (double)m.Ib[0]);
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscFunctionReturn(0);
}

/* After the bodies exist: the wall slots, the default reference points, the check of the TS type,
   and the velocities of the moving walls at the current time. */
PetscErrorCode SPHRigidSetUp_Private(SPH sph)
{
  SPHRigid_Private *rg   = Rigid(sph);
  MPI_Comm          comm = PetscObjectComm((PetscObject)sph);
  PetscBool         anyrigid = PETSC_FALSE, verlet;

  PetscFunctionBegin;
  if ((PetscInt)rg->body.size() < sph->nbodies) rg->body.resize(sph->nbodies);
  rg->walls.clear();
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    sph->bparams[b].wslot = -1;
    if (sph->bodies[b].kind != SPH_BODY_WALL) continue;
    sph->bparams[b].wslot = (PetscInt)rg->walls.size();
    rg->walls.push_back(b);
    SPHRigidBody_Private &m = rg->body[b];
    if (!m.centre_set) {
      PetscReal lo[3], hi[3];
      SPHBodyRegionBounds_Private(sph, &sph->bodies[b], lo, hi);
      for (PetscInt d = 0; d < 3; d++) m.c0[d] = d < sph->dim ? 0.5 * (lo[d] + hi[d]) : 0.0;
    }
    if (m.rigid) anyrigid = PETSC_TRUE;
  }
  rg->force.assign(rg->walls.size() * 6, 0.0);
  rg->cref.assign(rg->walls.size() * 3, 0.0);
  if (!rg->restored) PetscCall(FreeBodiesSetUp(sph));
  if (anyrigid) {
    PetscCall(PetscObjectTypeCompare((PetscObject)sph->ts, TSSPHVERLET, &verlet));
    for (PetscInt b = 0; b < sph->nbodies; b++)
      PetscCheck(!rg->body[b].rigid || verlet, comm, PETSC_ERR_ARG_INCOMP, "body %s: -%smotion %s%s needs -ts_type sphverlet, which places moving walls at its drift times (got -ts_type %s)", sph->bodies[b].name, sph->bodies[b].prefix, SPHMotionTypes[rg->body[b].type],
                 rg->body[b].omega != 0 ? " with an -angular_velocity" : "", ((PetscObject)sph->ts)->type_name);
    PetscReal *state;
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
    PetscCall(SPHRigidPlace_Private(sph, state, sph->time, sph->time));
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  }
  PetscFunctionReturn(0);
}

PetscBool SPHRigidAny_Private(SPH sph)
{
  if (!sph->rigid) return PETSC_FALSE;
  for (const SPHRigidBody_Private &m : sph->rigid->body)
    if (m.rigid) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* Carry the owned particles of the moving walls (u: the owned state blocks) from t1 to t2 by their
   rigid maps, and set their velocities at t2. */
PetscErrorCode SPHRigidPlace_Private(SPH sph, PetscReal *u, PetscReal t1, PetscReal t2)
{
  const PetscInt dim = sph->dim, bs = sph->bs;
  PetscInt       n, *body;
  struct Map {
    PetscReal c1[3], c2[3], axis[3], dth, V[3], w[3];
  } map[SPH_MAX_BODIES];

  PetscFunctionBegin;
  if (!SPHRigidAny_Private(sph)) PetscFunctionReturn(0);
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    SPHRigidBody_Private &m = sph->rigid->body[b];
    Map                  &mp = map[b];
    if (!m.rigid) continue;
    if (m.type == SPH_MOTION_FREE) { /* the body's own state: a drift of t2 - t1 with its velocities */
      const PetscReal h = t2 - t1;
      PetscReal       wn = 0;
      for (PetscInt d = 0; d < 3; d++) {
        mp.c1[d] = m.c[d];
        mp.c2[d] = m.c[d] + h * m.Vf[d];
        mp.V[d]  = m.Vf[d];
        mp.w[d]  = m.w[d];
        wn += m.w[d] * m.w[d];
      }
      wn = PetscSqrtReal(wn);
      for (PetscInt d = 0; d < 3; d++) mp.axis[d] = dim == 2 ? (d == 2 ? 1.0 : 0.0) : (wn > 0 ? m.w[d] / wn : 0.0);
      mp.dth = dim == 2 ? h * m.w[2] : h * wn;
      for (PetscInt d = 0; d < 3; d++) m.c[d] = mp.c2[d];
      if (dim == 2) m.q[0] += mp.dth;
      else if (mp.dth != 0) { /* q <- dq q, dq the rotation by dth about the axis */
        const Eigen::Quaterniond dq(Eigen::AngleAxisd(mp.dth, Eigen::Vector3d(mp.axis[0], mp.axis[1], mp.axis[2])));
        Eigen::Quaterniond       qq(m.q[0], m.q[1], m.q[2], m.q[3]);
        qq = (dq * qq).normalized();
        m.q[0] = qq.w(), m.q[1] = qq.x(), m.q[2] = qq.y(), m.q[3] = qq.z();
      }
      continue;
    }
    PetscReal C1[3], C2[3], th1, th2, w;
    MotionDisplacement(m, dim, t1, C1, &th1);
    MotionDisplacement(m, dim, t2, C2, &th2);
    for (PetscInt d = 0; d < 3; d++) {
      mp.c1[d]   = m.c0[d] + C1[d];
      mp.c2[d]   = m.c0[d] + C2[d];
      mp.axis[d] = dim == 2 ? (d == 2 ? 1.0 : 0.0) : m.axis[d];
    }
    mp.dth = th2 - th1;
    MotionVelocity(m, dim, t2, mp.V, &w);
    for (PetscInt d = 0; d < 3; d++) mp.w[d] = w * mp.axis[d];
  }
  for (PetscInt b = 0; b < sph->nbodies; b++) /* the rigid motion the pair loops see (interface friction, src/sph/rates.cpp) */
    if (sph->rigid->body[b].rigid)
      for (PetscInt d = 0; d < 3; d++) {
        sph->bparams[b].rv[d] = map[b].V[d];
        sph->bparams[b].rw[d] = map[b].w[d];
        sph->bparams[b].rc[d] = map[b].c2[d];
      }
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
#pragma omp parallel for schedule(static)
  for (PetscInt p = 0; p < n; p++) {
    const PetscInt b = body[p];
    if (!sph->bparams[b].rigid) continue;
    const Map &mp = map[b];
    PetscReal *up = u + (size_t)p * bs, r[3] = {0, 0, 0}, y[3], wr[3];
    for (PetscInt d = 0; d < dim; d++) r[d] = up[d] - mp.c1[d];
    if (mp.dth != 0) Rotate(dim, mp.axis, mp.dth, r, y);
    else
      for (PetscInt d = 0; d < 3; d++) y[d] = r[d];
    if (t2 != t1) /* t1 = t2 (set-up, restart): the velocities only, the positions kept bit for bit */
      for (PetscInt d = 0; d < dim; d++) up[d] = mp.c2[d] + y[d];
    for (PetscInt d = 0; d < dim; d++) y[d] = up[d] - mp.c2[d]; /* the velocity from the stored position alone: a restart recomputes it bit for bit */
    Cross(mp.w, y, wr);
    for (PetscInt d = 0; d < dim; d++) up[dim + d] = mp.V[d] + wr[d];
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscFunctionReturn(0);
}

/* The kick of the free bodies (after the particles' kick, with the force of the same kick):
   M dV/dt = F + load + M g, and for the rotation I dw/dt = M_c - w x I w with I = R I_b R^T
   (2D: I_zz dw/dt = M_z). Held degrees of freedom keep their velocity. */
PetscErrorCode SPHRigidKick_Private(SPH sph, PetscReal dt)
{
  SPHRigid_Private *rg = sph->rigid;

  PetscFunctionBegin;
  if (!rg) PetscFunctionReturn(0);
  for (PetscInt s = 0; s < (PetscInt)rg->walls.size(); s++) {
    SPHRigidBody_Private &m = rg->body[rg->walls[s]];
    if (m.type != SPH_MOTION_FREE) continue;
    const PetscReal *f = &rg->force[6 * s];
    for (PetscInt d = 0; d < sph->dim; d++)
      if (!m.fixdof[d]) m.Vf[d] += dt * ((f[d] + m.load[d]) / m.mass + sph->gravity[d]);
    if (m.fixdof[3]) continue;
    if (sph->dim == 2) m.w[2] += dt * f[5] / m.Ib[0];
    else {
      const Eigen::Quaterniond qq(m.q[0], m.q[1], m.q[2], m.q[3]);
      const Eigen::Matrix3d    R = qq.toRotationMatrix();
      Eigen::Matrix3d          Ib;
      Ib << m.Ib[0], m.Ib[3], m.Ib[5], m.Ib[3], m.Ib[1], m.Ib[4], m.Ib[5], m.Ib[4], m.Ib[2];
      const Eigen::Matrix3d I = R * Ib * R.transpose();
      const Eigen::Vector3d w(m.w[0], m.w[1], m.w[2]), M(f[3], f[4], f[5]);
      const Eigen::Vector3d dw = I.ldlt().solve(M - w.cross(I * w));
      for (PetscInt d = 0; d < 3; d++) m.w[d] += dt * dw(d);
    }
  }
  PetscFunctionReturn(0);
}

/* The free bodies' state for a checkpoint, in body order: c(3) V(3) w(3) q(4) mass I_b(6). */
#define SPH_RIGID_STATE 20
PetscInt SPHRigidStateSize_Private(SPH sph)
{
  PetscInt n = 0;
  if (sph->rigid)
    for (const SPHRigidBody_Private &m : sph->rigid->body)
      if (m.type == SPH_MOTION_FREE) n += SPH_RIGID_STATE;
  return n;
}

void SPHRigidGetState_Private(SPH sph, std::vector<PetscReal> &v)
{
  v.clear();
  if (!sph->rigid) return;
  for (const SPHRigidBody_Private &m : sph->rigid->body) {
    if (m.type != SPH_MOTION_FREE) continue;
    v.insert(v.end(), m.c, m.c + 3);
    v.insert(v.end(), m.Vf, m.Vf + 3);
    v.insert(v.end(), m.w, m.w + 3);
    v.insert(v.end(), m.q, m.q + 4);
    v.push_back(m.mass);
    v.insert(v.end(), m.Ib, m.Ib + 6);
  }
}

void SPHRigidSetState_Private(SPH sph, const std::vector<PetscReal> &v)
{
  size_t k = 0;
  for (SPHRigidBody_Private &m : sph->rigid->body) {
    if (m.type != SPH_MOTION_FREE) continue;
    for (PetscInt d = 0; d < 3; d++) m.c[d] = v[k++];
    for (PetscInt d = 0; d < 3; d++) m.Vf[d] = v[k++];
    for (PetscInt d = 0; d < 3; d++) m.w[d] = v[k++];
    for (PetscInt d = 0; d < 4; d++) m.q[d] = v[k++];
    m.mass = v[k++];
    for (PetscInt d = 0; d < 6; d++) m.Ib[d] = v[k++];
  }
  sph->rigid->restored = PETSC_TRUE;
}

/* ---------------------------------------------------------------- reaction */

/* Before a kick at time t: one empty list of particle reactions per thread, and the reference
   points. Returns the slot count (0: no wall body). */
PetscInt SPHRigidForceBegin_Private(SPH sph, PetscReal t, std::vector<SPHWallReaction_Private> **Rw, const PetscReal **cref)
{
  SPHRigid_Private *rg = sph->rigid;
  *Rw                  = NULL;
  *cref                = NULL;
  if (!rg || rg->walls.empty()) return 0;
  const PetscInt nw = (PetscInt)rg->walls.size();
  rg->Rw.resize((size_t)omp_get_max_threads());
  for (auto &l : rg->Rw) l.clear(); /* keeps the capacity: no allocation after the first kicks */
  for (PetscInt s = 0; s < nw; s++) Centre(sph, rg->walls[s], t, &rg->cref[3 * s]);
  *Rw   = rg->Rw.data();
  *cref = rg->cref.data();
  return nw;
}

/* After the kick: the particles' reactions summed in particle order (a particle's entries lie
   together, in its neighbour order, in the list of the thread that swept it; the merge is stable),
   so that any thread count gives the same bits; then over the ranks. */
PetscErrorCode SPHRigidForceEnd_Private(SPH sph, PetscReal t)
{
  SPHRigid_Private *rg = sph->rigid;

  PetscFunctionBegin;
  if (!rg || rg->walls.empty()) PetscFunctionReturn(0);
  const PetscInt                       nw = (PetscInt)rg->walls.size(), nc = nw * 6;
  std::vector<PetscReal>               loc(nc, 0.0);
  std::vector<SPHWallReaction_Private> all;
  size_t                               n = 0;
  for (const auto &l : rg->Rw) n += l.size();
  all.reserve(n);
  for (const auto &l : rg->Rw) all.insert(all.end(), l.begin(), l.end());
  std::stable_sort(all.begin(), all.end(), [](const SPHWallReaction_Private &a, const SPHWallReaction_Private &b) { return a.i < b.i; });
  for (const auto &e : all)
    for (PetscInt k = 0; k < 6; k++) loc[6 * e.slot + k] += e.f[k];
  PetscCall(MPIU_Allreduce(loc.data(), rg->force.data(), (PetscMPIInt)nc, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sph)));
  rg->tforce     = t;
  rg->have_force = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* After a step: the step's force into the history, and a row of the CSV every -sph_force_interval steps. */
PetscErrorCode SPHRigidRecord_Private(SPH sph)
{
  SPHRigid_Private *rg = sph->rigid;
  PetscMPIInt       rank;

  PetscFunctionBegin;
  if (!rg || rg->walls.empty() || !rg->have_force) PetscFunctionReturn(0);
  const PetscInt nw = (PetscInt)rg->walls.size();
  rg->hist.push_back(rg->tforce);
  rg->hist.insert(rg->hist.end(), rg->force.begin(), rg->force.end());
  if (!rg->csv_interval || sph->step % rg->csv_interval) PetscFunctionReturn(0);
  MPI_Comm comm = PetscObjectComm((PetscObject)sph);
  char     file[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN + 8];
  int      err = 0; /* rank 0 writes; 1: cannot write the new file, 2: cannot append */
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscSNPrintf(file, sizeof(file), "%s/body_forces.csv", sph->output_dir));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", file));
  if (!rg->csv_started) PetscCall(SPHMakeDirectory_Private(comm, sph->output_dir));
  if (rank == 0) {
    if (!rg->csv_started) {
      /* a fresh run starts the file; a restart keeps the rows before its step (written anew, then renamed) */
      std::vector<std::string> keep;
      if (sph->restart_file[0]) {
        std::ifstream in(file);
        std::string   line;
        while (std::getline(in, line)) {
          if (line.empty() || line[0] == 't') continue;
          long long st = -1;
          if (sscanf(line.c_str(), "%*[^,],%lld", &st) == 1 && st < sph->step) keep.push_back(line);
        }
      }
      FILE *fp = fopen(tmp, "w");
      if (!fp) err = 1;
      else {
        fprintf(fp, "time,step,body,fx,fy,fz,mx,my,mz\n");
        for (const std::string &l : keep) fprintf(fp, "%s\n", l.c_str());
        if (fclose(fp) != 0 || rename(tmp, file) != 0) err = 1;
      }
    }
    FILE *fp = err ? NULL : fopen(file, "a");
    if (!err && !fp) err = 2;
    if (fp) {
      for (PetscInt s = 0; s < nw; s++) {
        const PetscReal *f = &rg->force[6 * s];
        fprintf(fp, "%.10g,%lld,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", (double)rg->tforce, (long long)sph->step, sph->bodies[rg->walls[s]].name, (double)f[0], (double)f[1], (double)f[2], (double)f[3], (double)f[4], (double)f[5]);
      }
      if (fclose(fp) != 0) err = 2;
    }
  }
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(err != 1, comm, PETSC_ERR_FILE_OPEN, "-sph_force_interval: cannot write %s (-sph_output_dir %s)", tmp, sph->output_dir);
  PetscCheck(err != 2, comm, PETSC_ERR_FILE_WRITE, "-sph_force_interval: cannot append to %s", file);
  rg->csv_started = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* The summary's "bodies": every wall body's last force and moment, and their history (at most about
   2000 samples of the per-step record). */
PetscErrorCode SPHRigidWriteSummary_Private(SPH sph, FILE *fp)
{
  SPHRigid_Private *rg = sph->rigid;

  PetscFunctionBegin;
  if (!rg || rg->walls.empty()) PetscFunctionReturn(0);
  const PetscInt nw = (PetscInt)rg->walls.size(), rec = 1 + 6 * nw, ns = (PetscInt)(rg->hist.size() / rec), every = PetscMax(1, ns / 2000);
  static const char *cname[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
  fprintf(fp, "  \"bodies\": {");
  for (PetscInt s = 0; s < nw; s++) {
    const PetscInt              b = rg->walls[s];
    const SPHRigidBody_Private &m = rg->body[b];
    const PetscReal            *f = &rg->force[6 * s];
    fprintf(fp, "%s\"%s\": {\"motion\": \"%s\", \"moving\": %s, \"centre\": [%.10g, %.10g, %.10g], \"time\": %.10g, \"force\": [%.10g, %.10g, %.10g], \"moment\": [%.10g, %.10g, %.10g], \"history\": {\"time\": [", s ? ", " : "", sph->bodies[b].name, SPHMotionTypes[m.type],
            (m.rigid || m.V[0] != 0 || m.V[1] != 0 || m.V[2] != 0) ? "true" : "false", (double)m.c0[0], (double)m.c0[1], (double)m.c0[2], (double)rg->tforce, (double)f[0], (double)f[1], (double)f[2], (double)f[3], (double)f[4], (double)f[5]);
    for (PetscInt k = 0; k < ns; k += every) fprintf(fp, "%s%.10g", k ? ", " : "", (double)rg->hist[(size_t)k * rec]);
    for (PetscInt c = 0; c < 6; c++) {
      fprintf(fp, "], \"%s\": [", cname[c]);
      for (PetscInt k = 0; k < ns; k += every) fprintf(fp, "%s%.10g", k ? ", " : "", (double)rg->hist[(size_t)k * rec + 1 + 6 * s + c]);
    }
    fprintf(fp, "]}");
    if (m.type == SPH_MOTION_FREE)
      fprintf(fp, ", \"free\": {\"mass\": %.10g, \"centre\": [%.10g, %.10g, %.10g], \"velocity\": [%.10g, %.10g, %.10g], \"angular_velocity\": [%.10g, %.10g, %.10g], \"orientation\": [%.10g, %.10g, %.10g, %.10g]}", (double)m.mass, (double)m.c[0], (double)m.c[1], (double)m.c[2], (double)m.Vf[0], (double)m.Vf[1], (double)m.Vf[2], (double)m.w[0],
              (double)m.w[1], (double)m.w[2], (double)m.q[0], (double)m.q[1], (double)m.q[2], (double)m.q[3]);
    fprintf(fp, "}");
  }
  fprintf(fp, "},\n");
  PetscFunctionReturn(0);
}

/*@C
  SPHGetBodyForce - the force and moment the material (soil, water) exerted on a wall body in the
  last step's kick: F = -sum m_i a_ij over the pairs of the body's particles j with the others i,
  the moment about the body's reference point (-<body>_rotation_centre, moving with the body).

  Collective-free (every rank holds the reduced values). Input: sph, the body's name.
  Output: force[3] [N, per metre of thickness in 2D], moment[3] [N m; 2D: moment[2] only].
@*/
PetscErrorCode SPHGetBodyForce(SPH sph, const char name[], PetscReal force[3], PetscReal moment[3])
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sph, SPH_CLASSID, 1);
  PetscCheck(sph->setupcalled, PetscObjectComm((PetscObject)sph), PETSC_ERR_ORDER, "SPHGetBodyForce before SPHSetUp");
  for (PetscInt b = 0; b < sph->nbodies; b++) {
    if (strcmp(sph->bodies[b].name, name)) continue;
    PetscCheck(sph->bodies[b].kind == SPH_BODY_WALL, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SPHGetBodyForce: body %s is not a wall (-%stype wall); the force is reported on walls", name, sph->bodies[b].prefix);
    const PetscReal *f = &sph->rigid->force[6 * sph->bparams[b].wslot];
    for (PetscInt d = 0; d < 3; d++) {
      if (force) force[d] = f[d];
      if (moment) moment[d] = f[3 + d];
    }
    PetscFunctionReturn(0);
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SPHGetBodyForce: no body %s (-sph_bodies)", name);
}

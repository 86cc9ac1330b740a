/*
   The geometry of bodies: each body (and each cutting shape of -sph_shapes) reads its shape from
   options with its own prefix, and the set-up asks what region it occupies.

     block      -<b>_lower, -<b>_upper: a filled box (walls too)
     tank       -<b>_lower, -<b>_upper: wall layers just outside the box, open at the top
     cylinder   -<b>_center, -<b>_radius (a disc in 2D); 3D also -<b>_axis, -<b>_length
     sphere     -<b>_center, -<b>_radius (a disc in 2D)
     polygon    2D: -<b>_vertices x0,y0,x1,y1,... (any simple polygon)
     extrusion  3D: -<b>_vertices (the polygon in the plane of the two other axes, e.g. (x, z) for
                -<b>_extrusion_axis y) and -<b>_extrusion_range lo,hi
     profile    2D ground: -<b>_profile x0,y0,x1,y1,... (the surface, x increasing) and -<b>_base
     heightmap  3D ground: -<b>_file (a grid of heights, include/gsphgeometry.h) and -<b>_base
     stl        3D: -<b>_file (ASCII or binary STL, closed and manifold), -<b>_scale, -<b>_translate
   The shapes themselves are gsph::geom (include/gsphgeometry.h; CGAL for the meshes). A body of a
   shape other than block or tank fills its lattice (origin the shape's lower bounds, or
   -<b>_lattice_origin) with the points inside the shape; a wall body only with those within its
   -<b>_layers spacings of the boundary (the dummy particles the wall model needs). A block wall is
   filled, a tank is its layers, as before.

   Boolean placement: -<b>_subtract a,b removes from body b the points inside body a's region (its
   box, a tank's layers, its shape) or inside a cutting shape a of -sph_shapes (a region of its own
   prefix, without particles). A cut by a body leaves half a spacing of clearance to the cutter's
   boundary, so that the two bodies' particles are never closer than dp/2; a cut by a pure shape is
   exact (a slope cut from a block). Two bodies neither of which cuts the other must not overlap
   (SPHCheckOverlaps_Private): a particle inside another body's region (deeper than 1% of a
   spacing, against rounding on a shared boundary) is an error naming both bodies; bodies that
   touch leave their particles half a spacing either side of the common face.
*/
#include "../sph/sphimpl.h"
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

using gsph::geom::Point;
using gsph::geom::Point2;

/* A file named by an option: as given if it can be read, else relative to the case directory. */
static PetscErrorCode ResolveFile(SPH sph, const SPHBody *b, const char opt[], const char given[], std::string &path)
{
  PetscFunctionBegin;
  path = given;
  if (access(path.c_str(), R_OK) == 0) PetscFunctionReturn(0);
  if (given[0] != '/' && sph->case_dir[0]) {
    const std::string alt = std::string(sph->case_dir) + "/" + given;
    if (access(alt.c_str(), R_OK) == 0) {
      path = alt;
      PetscFunctionReturn(0);
    }
    SETERRQ(PetscObjectComm((PetscObject)sph), PETSC_ERR_FILE_OPEN, "body %s: -%s%s %s: cannot read the file (nor %s)", b->name, b->prefix, opt, given, alt.c_str());
  }
  SETERRQ(PetscObjectComm((PetscObject)sph), PETSC_ERR_FILE_OPEN, "body %s: -%s%s %s: cannot read the file", b->name, b->prefix, opt, given);
}

PetscErrorCode SPHBodyResolveFile_Private(SPH sph, const SPHBody *b, const char opt[], const char given[], std::string &path)
{
  PetscFunctionBegin;
  PetscCall(ResolveFile(sph, b, opt, given, path));
  PetscFunctionReturn(0);
}

/* A real array option of exactly want values (want < 0: an even number, at least -want). */
static PetscErrorCode RealArray(SPH sph, const SPHBody *b, PetscOptionItems *PetscOptionsObject, const char opt[], const char help[], std::vector<PetscReal> &v, PetscInt want, PetscBool required)
{
  PetscInt  n = want > 0 ? want : 2 * 8192;
  PetscBool set;
  char      name[96];
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);

  PetscFunctionBegin;
  std::vector<PetscReal> buf(n, 0.0);
  if (!v.empty())
    for (size_t k = 0; k < v.size() && k < buf.size(); k++) buf[k] = v[k];
  PetscCall(PetscSNPrintf(name, sizeof(name), "-%s", opt));
  PetscCall(PetscOptionsRealArray(name, help, "None", buf.data(), &n, &set));
  if (!set) {
    PetscCheck(!required, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape %s needs -%s%s", b->name, b->prefix, SPHShapes[b->shape], b->prefix, opt);
    PetscFunctionReturn(0);
  }
  if (want > 0) PetscCheck(n == want, comm, PETSC_ERR_ARG_SIZ, "body %s: -%s%s has %" PetscInt_FMT " values, it takes %" PetscInt_FMT, b->name, b->prefix, opt, n, want);
  else PetscCheck(n % 2 == 0 && n >= -want, comm, PETSC_ERR_ARG_SIZ, "body %s: -%s%s has %" PetscInt_FMT " values, it takes pairs (x, y), at least %" PetscInt_FMT " values", b->name, b->prefix, opt, n, -want);
  for (PetscInt k = 0; k < n; k++) PetscCheck(PetscIsNormalReal(buf[k]) || buf[k] == 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%s%s value %" PetscInt_FMT " is %g, not a finite number", b->name, b->prefix, opt, k, (double)buf[k]);
  v.assign(buf.begin(), buf.begin() + n);
  PetscFunctionReturn(0);
}

static PetscErrorCode Built(SPH sph, const SPHBody *b, const char opt[], const gsph::geom::Status &st)
{
  PetscFunctionBegin;
  PetscCheck(st.ok, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_WRONG, "body %s: -%s%s: %s", b->name, b->prefix, opt, st.message.c_str());
  PetscFunctionReturn(0);
}

static std::vector<Point2> Pairs(const std::vector<PetscReal> &v)
{
  std::vector<Point2> p(v.size() / 2);
  for (size_t k = 0; k < p.size(); k++) p[k] = {v[2 * k], v[2 * k + 1]};
  return p;
}

PetscErrorCode SPHBodyReadGeometry_Private(SPH sph, SPHBody *b, PetscBool isbody)
{
  MPI_Comm       comm  = PetscObjectComm((PetscObject)sph);
  const PetscInt dim   = sph->dim;
  PetscInt       shape = SPH_SHAPE_BLOCK, axis = 1;
  PetscBool      set;
  char           file[PETSC_MAX_PATH_LEN] = "";
  PetscReal      scale = 1, base = 0, radius = -1, length = -1;
  PetscBool      lattice_set             = PETSC_FALSE;
  static const char *const axes[]        = {"x", "y", "z", "SPHAxis", "SPH_AXIS_", NULL};
  std::vector<PetscReal> lower, upper, center, ax = {0, 0, 1}, verts, range, prof, trans = {0, 0, 0}, origin;
  char           help[256];

  PetscFunctionBegin;
  SPHBodyDestroyGeometry_Private(b);
  b->subtract[0] = 0;
  PetscOptionsBegin(comm, b->prefix, isbody ? "Body geometry" : "Cutting shape (-sph_shapes)", "SPH");
  PetscCall(PetscSNPrintf(help, sizeof(help), "Geometry: block (filled box), tank (wall layers around an open box), cylinder, sphere, polygon (2D), extrusion (3D), profile (2D ground), heightmap (3D ground), stl (3D)"));
  PetscCall(PetscOptionsEList("-shape", help, "None", SPHShapes, SPH_SHAPE_COUNT, SPHShapes[shape], &shape, NULL));
  b->shape = (SPHShape)shape;
  PetscCheck(isbody || shape != SPH_SHAPE_TANK, comm, PETSC_ERR_ARG_WRONG, "shape %s: -%sshape tank is a wall body, not a cutting shape", b->name, b->prefix);
  switch (shape) {
  case SPH_SHAPE_BLOCK:
  case SPH_SHAPE_TANK:
    PetscCall(RealArray(sph, b, PetscOptionsObject, "lower", "Lower corner of the box [m] (required)", lower, dim, PETSC_FALSE));
    PetscCheck(!lower.empty(), comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option -%slower (m, %" PetscInt_FMT " values)", b->name, b->prefix, dim);
    PetscCall(RealArray(sph, b, PetscOptionsObject, "upper", "Upper corner of the box [m] (required)", upper, dim, PETSC_FALSE));
    PetscCheck(!upper.empty(), comm, PETSC_ERR_ARG_WRONG, "body %s: missing required option -%supper (m, %" PetscInt_FMT " values)", b->name, b->prefix, dim);
    break;
  case SPH_SHAPE_CYLINDER:
  case SPH_SHAPE_SPHERE:
    PetscCall(RealArray(sph, b, PetscOptionsObject, "center", "Centre [m] (required)", center, dim, PETSC_TRUE));
    PetscCall(PetscOptionsReal("-radius", "Radius [m] (required)", "None", radius, &radius, &set));
    PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape %s needs -%sradius", b->name, b->prefix, SPHShapes[shape], b->prefix);
    if (shape == SPH_SHAPE_CYLINDER && dim == 3) {
      PetscCall(RealArray(sph, b, PetscOptionsObject, "axis", "Direction of the cylinder's axis (3D) [-]", ax, 3, PETSC_FALSE));
      PetscCall(PetscOptionsReal("-length", "Length of the cylinder along its axis, centred on -center (3D) [m] (required)", "None", length, &length, &set));
      PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape cylinder needs -%slength in 3D", b->name, b->prefix, b->prefix);
    }
    break;
  case SPH_SHAPE_POLYGON:
    PetscCheck(dim == 2, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape polygon is 2D; in 3D extrude it (-%sshape extrusion)", b->name, b->prefix, b->prefix);
    PetscCall(RealArray(sph, b, PetscOptionsObject, "vertices", "Polygon vertices x0,y0,x1,y1,... in order, not closed (2D, any simple polygon) [m]", verts, -6, PETSC_TRUE));
    break;
  case SPH_SHAPE_EXTRUSION:
    PetscCheck(dim == 3, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape extrusion is 3D (in 2D use -%sshape polygon)", b->name, b->prefix, b->prefix);
    PetscCall(RealArray(sph, b, PetscOptionsObject, "vertices", "Polygon vertices in the plane of the two other axes, in increasing order (x,z for an extrusion along y) [m]", verts, -6, PETSC_TRUE));
    PetscCall(PetscOptionsEList("-extrusion_axis", "Axis of the extrusion: x, y or z", "None", axes, 3, axes[axis], &axis, NULL));
    PetscCall(RealArray(sph, b, PetscOptionsObject, "extrusion_range", "Extent lo,hi of the extrusion along its axis [m] (required)", range, 2, PETSC_TRUE));
    PetscCheck(range[0] < range[1], comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%sextrusion_range %g,%g: the lower end is not below the upper", b->name, b->prefix, (double)range[0], (double)range[1]);
    break;
  case SPH_SHAPE_PROFILE:
    PetscCheck(dim == 2, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape profile is 2D (in 3D use -%sshape heightmap or extrusion)", b->name, b->prefix, b->prefix);
    PetscCall(RealArray(sph, b, PetscOptionsObject, "profile", "Ground surface x0,y0,x1,y1,... with x increasing (2D); the body lies below it down to -base [m]", prof, -4, PETSC_TRUE));
    PetscCall(PetscOptionsReal("-base", "Bottom of a profile or height map body (y in 2D, z in 3D) [m] (required)", "None", base, &base, &set));
    PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape profile needs -%sbase", b->name, b->prefix, b->prefix);
    break;
  case SPH_SHAPE_HEIGHTMAP:
  case SPH_SHAPE_STL:
    PetscCheck(dim == 3, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape %s is 3D", b->name, b->prefix, SPHShapes[shape]);
    PetscCall(PetscOptionsString("-file", "File of a heightmap (grid of heights) or stl (closed triangle surface) shape; relative names also in the case's directory", "None", file, file, sizeof(file), &set));
    PetscCheck(set && file[0], comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape %s needs -%sfile", b->name, b->prefix, SPHShapes[shape], b->prefix);
    if (shape == SPH_SHAPE_HEIGHTMAP) {
      PetscCall(PetscOptionsReal("-base", "Bottom of a profile or height map body (y in 2D, z in 3D) [m] (required)", "None", base, &base, &set));
      PetscCheck(set, comm, PETSC_ERR_ARG_WRONG, "body %s: -%sshape heightmap needs -%sbase", b->name, b->prefix, b->prefix);
    } else {
      PetscCall(PetscOptionsReal("-scale", "Scale of an STL file's coordinates, x -> scale x + translate (e.g. 0.001 for mm) [-]", "None", scale, &scale, NULL));
      PetscCall(RealArray(sph, b, PetscOptionsObject, "translate", "Translation of an STL file's coordinates after scaling [m]", trans, 3, PETSC_FALSE));
    }
    break;
  }
  PetscCall(PetscOptionsString("-subtract", "Bodies or cutting shapes (-sph_shapes) whose regions are removed from this body, comma separated", "None", b->subtract, b->subtract, sizeof(b->subtract), NULL));
  PetscCall(RealArray(sph, b, PetscOptionsObject, "lattice_origin", "A point of the body's particle lattice (particles at origin + (i + 1/2) dp); default: the shape's lower bounds [m]", origin, dim, PETSC_FALSE));
  PetscOptionsEnd();
  lattice_set = (PetscBool)!origin.empty();
  PetscCheck(!lattice_set || shape != SPH_SHAPE_BLOCK || !isbody, comm, PETSC_ERR_ARG_WRONG, "body %s: -%slattice_origin is for shapes other than block and tank (a block's lattice starts at -%slower)", b->name, b->prefix, b->prefix);
  PetscCheck(!lattice_set || shape != SPH_SHAPE_TANK, comm, PETSC_ERR_ARG_WRONG, "body %s: -%slattice_origin is for shapes other than block and tank (a tank's lattice starts at -%slower)", b->name, b->prefix, b->prefix);

  std::unique_ptr<gsph::geom::Shape> g;
  Point c = {0, 0, 0}, a = {ax[0], ax[1], ax[2]};
  for (PetscInt d = 0; d < (PetscInt)center.size(); d++) c[d] = center[d];
  switch (shape) {
  case SPH_SHAPE_BLOCK:
  case SPH_SHAPE_TANK:
    for (PetscInt d = 0; d < 3; d++) {
      b->lower[d] = d < dim ? lower[d] : 0;
      b->upper[d] = d < dim ? upper[d] : 0;
    }
    for (PetscInt d = 0; d < dim; d++)
      PetscCheck(b->upper[d] > b->lower[d], comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%supper[%" PetscInt_FMT "] %g is not above -%slower[%" PetscInt_FMT "] %g", b->name, b->prefix, d, (double)b->upper[d], b->prefix, d, (double)b->lower[d]);
    if (!isbody) PetscCall(Built(sph, b, "lower", gsph::geom::MakeBox((int)dim, Point{b->lower[0], b->lower[1], b->lower[2]}, Point{b->upper[0], b->upper[1], b->upper[2]}, g)));
    break;
  case SPH_SHAPE_CYLINDER:
  case SPH_SHAPE_SPHERE:
    if (dim == 3 && shape == SPH_SHAPE_CYLINDER) PetscCall(Built(sph, b, "radius", gsph::geom::MakeCylinder(c, a, radius, length, g)));
    else PetscCall(Built(sph, b, "radius", gsph::geom::MakeBall((int)dim, c, radius, g)));
    break;
  case SPH_SHAPE_POLYGON: PetscCall(Built(sph, b, "vertices", gsph::geom::MakePolygon(Pairs(verts), g))); break;
  case SPH_SHAPE_EXTRUSION: PetscCall(Built(sph, b, "vertices", gsph::geom::MakeExtrusion(Pairs(verts), (int)axis, range[0], range[1], g))); break;
  case SPH_SHAPE_PROFILE: {
    std::vector<double> x, y;
    for (size_t k = 0; 2 * k + 1 < prof.size(); k++) {
      x.push_back(prof[2 * k]);
      y.push_back(prof[2 * k + 1]);
    }
    PetscCall(Built(sph, b, "profile", gsph::geom::MakeProfile(x, y, base, g)));
  } break;
  case SPH_SHAPE_HEIGHTMAP:
  case SPH_SHAPE_STL: {
    std::string path;
    PetscCall(ResolveFile(sph, b, "file", file, path));
    if (shape == SPH_SHAPE_HEIGHTMAP) PetscCall(Built(sph, b, "file", gsph::geom::ReadHeightMap(path, base, g)));
    else PetscCall(Built(sph, b, "file", gsph::geom::ReadSTL(path, scale, Point{trans[0], trans[1], trans[2]}, g)));
  } break;
  }
  if (g) {
    const gsph::geom::Bounds bb = g->bounds();
    for (PetscInt d = 0; d < 3; d++) {
      b->lower[d] = bb.lo[d];
      b->upper[d] = bb.hi[d];
    }
    b->geom = g.release();
  }
  for (PetscInt d = 0; d < 3; d++) b->origin[d] = lattice_set && d < dim ? origin[d] : b->lower[d];
  PetscFunctionReturn(0);
}

void SPHBodyDestroyGeometry_Private(SPHBody *b)
{
  delete b->geom;
  b->geom = NULL;
}

PetscErrorCode SPHBodyResolveCuts_Private(SPH sph, SPHBody *b, const char list[])
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sph);
  std::string s(list);

  PetscFunctionBegin;
  b->ncut = 0;
  while (!s.empty()) {
    const size_t comma = s.find(',');
    std::string  name  = s.substr(0, comma);
    s                  = comma == std::string::npos ? "" : s.substr(comma + 1);
    while (!name.empty() && name.front() == ' ') name.erase(0, 1);
    while (!name.empty() && name.back() == ' ') name.pop_back();
    if (name.empty()) continue;
    PetscInt found = PETSC_MIN_INT;
    for (PetscInt k = 0; k < sph->nbodies; k++)
      if (name == sph->bodies[k].name) found = k;
    for (PetscInt k = 0; k < sph->nshapes; k++)
      if (name == sph->shapes[k].name) found = -1 - k;
    PetscCheck(found != PETSC_MIN_INT, comm, PETSC_ERR_ARG_WRONG, "body %s: -%ssubtract %s: no body (-sph_bodies) or cutting shape (-sph_shapes) of that name", b->name, b->prefix, name.c_str());
    PetscCheck(found < 0 || &sph->bodies[found] != b, comm, PETSC_ERR_ARG_WRONG, "body %s: -%ssubtract names the body itself", b->name, b->prefix);
    PetscCheck(b->ncut < 2 * SPH_MAX_BODIES, comm, PETSC_ERR_ARG_OUTOFRANGE, "body %s: -%ssubtract names more than %d regions", b->name, b->prefix, 2 * SPH_MAX_BODIES);
    b->cut[b->ncut++] = found;
  }
  PetscFunctionReturn(0);
}

/* Signed distance to a box (negative inside): inside, minus the distance to the nearest face; outside,
   the norm of the excess over the faces. */
static PetscReal BoxSignedDistance(PetscInt dim, const PetscReal lo[3], const PetscReal hi[3], const PetscReal x[3])
{
  PetscReal in = PETSC_MAX_REAL, out2 = 0;
  PetscBool inside = PETSC_TRUE;
  for (PetscInt d = 0; d < dim; d++) {
    const PetscReal e = PetscMax(lo[d] - x[d], x[d] - hi[d]);
    if (e > 0) {
      inside = PETSC_FALSE;
      out2 += e * e;
    }
    in = PetscMin(in, -e);
  }
  return inside ? -in : PetscSqrtReal(out2);
}

/* A tank's layers: the box grown by layers*dp (not above the top when open) minus the box (open
   upwards when the tank is open). */
static void TankBoxes(SPH sph, const SPHBody *b, PetscReal olo[3], PetscReal ohi[3], PetscReal ilo[3], PetscReal ihi[3])
{
  const PetscInt  dim = sph->dim;
  const PetscReal ext = b->layers * b->dp;
  for (PetscInt d = 0; d < 3; d++) {
    olo[d] = b->lower[d] - (d < dim ? ext : 0);
    ohi[d] = b->upper[d] + (d < dim && (d < dim - 1 || !b->open_top) ? ext : 0);
    ilo[d] = b->lower[d];
    ihi[d] = (d == dim - 1 && b->open_top) ? PETSC_MAX_REAL : b->upper[d];
  }
}

PetscReal SPHBodyRegionSignedDistance_Private(SPH sph, const SPHBody *b, const PetscReal x[3])
{
  if (b->geom) return b->geom->signed_distance(Point{x[0], x[1], sph->dim == 3 ? x[2] : 0.0});
  if (b->shape == SPH_SHAPE_TANK) {
    PetscReal olo[3], ohi[3], ilo[3], ihi[3];
    TankBoxes(sph, b, olo, ohi, ilo, ihi);
    return PetscMax(BoxSignedDistance(sph->dim, olo, ohi, x), -BoxSignedDistance(sph->dim, ilo, ihi, x));
  }
  return BoxSignedDistance(sph->dim, b->lower, b->upper, x);
}

PetscBool SPHBodyRegionContains_Private(SPH sph, const SPHBody *b, const PetscReal x[3])
{
  if (b->geom) return (PetscBool)b->geom->contains(Point{x[0], x[1], sph->dim == 3 ? x[2] : 0.0});
  return (PetscBool)(SPHBodyRegionSignedDistance_Private(sph, b, x) <= 0);
}

void SPHBodyRegionBounds_Private(SPH sph, const SPHBody *b, PetscReal lo[3], PetscReal hi[3])
{
  if (b->shape == SPH_SHAPE_TANK && !b->geom) {
    PetscReal ilo[3], ihi[3];
    TankBoxes(sph, b, lo, hi, ilo, ihi);
    return;
  }
  for (PetscInt d = 0; d < 3; d++) {
    lo[d] = b->lower[d];
    hi[d] = b->upper[d];
  }
}

PetscErrorCode SPHBodyCheckDomain_Private(SPH sph, const SPHBody *b)
{
  PetscReal lo[3], hi[3];

  PetscFunctionBegin;
  SPHBodyRegionBounds_Private(sph, b, lo, hi);
  for (PetscInt d = 0; d < sph->dim; d++)
    PetscCheck(lo[d] >= sph->domain_lo[d] && hi[d] <= sph->domain_hi[d], PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE,
               "body %s lies outside the domain: its %s spans [%g, %g] in direction %" PetscInt_FMT ", the domain (-sph_domain_lower/-sph_domain_upper) is [%g, %g]", b->name,
               b->shape == SPH_SHAPE_BLOCK || b->shape == SPH_SHAPE_TANK ? "box (-<body>_lower/-<body>_upper)" : "shape", (double)lo[d], (double)hi[d], d, (double)sph->domain_lo[d], (double)sph->domain_hi[d]);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHBodyLattice_Private(SPH sph, SPHBody *b)
{
  const PetscInt dim = sph->dim;

  PetscFunctionBegin;
  for (PetscInt d = 0; d < 3; d++) b->nlat[d] = 1;
  for (PetscInt d = 0; d < dim; d++) {
    if (b->shape == SPH_SHAPE_BLOCK || b->shape == SPH_SHAPE_TANK) {
      /* the box holds round(length/dp) particles per direction, from its lower corner */
      PetscInt  n   = (PetscInt)PetscFloorReal((b->upper[d] - b->lower[d]) / b->dp + 0.5);
      PetscReal ext = 0;
      PetscCheck(n >= 1, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "body %s: spacing -%sdp %g is larger than the box in direction %" PetscInt_FMT, b->name, b->prefix, (double)b->dp, d);
      if (b->shape == SPH_SHAPE_TANK) {
        const PetscInt top = (d == dim - 1 && b->open_top) ? 0 : b->layers;
        n += b->layers + top;
        ext = b->layers * b->dp;
      }
      b->nlat[d]   = n;
      b->origin[d] = b->lower[d] - ext;
    } else {
      /* a lattice covering the shape's bounds, through -lattice_origin when given */
      const PetscReal shift = PetscCeilReal((b->origin[d] - b->lower[d]) / b->dp);
      const PetscReal o     = b->origin[d] - PetscMax(0.0, shift) * b->dp;
      const PetscReal n     = PetscCeilReal((b->upper[d] - o) / b->dp);
      PetscCheck(n >= 1 && n < 1e9, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "body %s: %g lattice points of spacing -%sdp %g across the shape in direction %" PetscInt_FMT, b->name, (double)n, b->prefix, (double)b->dp, d);
      b->origin[d] = o;
      b->nlat[d]   = (PetscInt)n;
    }
    if (sph->periodic[d]) {
      /* a body across the whole period continues through the periodic side: the period must be a
         whole number of spacings (and a box exactly that many), or particles overlap or gap there */
      const PetscReal L = sph->domain_hi[d] - sph->domain_lo[d], tol = 1e-9 * L;
      PetscReal       blo[3], bhi[3];
      SPHBodyRegionBounds_Private(sph, b, blo, bhi);
      const PetscBool box = (PetscBool)(b->shape == SPH_SHAPE_BLOCK || b->shape == SPH_SHAPE_TANK);
      if (blo[d] <= sph->domain_lo[d] + tol && bhi[d] >= sph->domain_hi[d] - tol) {
        const PetscReal r = L / b->dp;
        PetscCheck(PetscAbsReal(r - PetscFloorReal(r + 0.5)) < 1e-6 && (!box || PetscAbsReal(b->nlat[d] * b->dp - L) < 1e-6 * b->dp), PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE,
                   "body %s spans the periodic direction %c: the period %g m must hold a whole number of its spacings -%sdp %g (%g do)%s", b->name, "xyz"[d], (double)L, b->prefix, (double)b->dp, (double)r, box ? " and its box the whole period, walls included" : "");
      }
    }
  }
  PetscCheck((PetscReal)b->nlat[0] * b->nlat[1] * b->nlat[2] < 4e18, PetscObjectComm((PetscObject)sph), PETSC_ERR_ARG_OUTOFRANGE, "body %s: the lattice of spacing %g has too many points", b->name, (double)b->dp);
  PetscFunctionReturn(0);
}

PetscErrorCode SPHCheckOverlaps_Private(SPH sph)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sph);
  PetscInt  n, *body;
  PetscReal *state;
  /* the deepest overlap found: depth, body a (the particle's), body b (the region), position */
  struct {
    PetscReal depth;
    PetscInt  a, b;
    PetscReal x[3];
  } worst = {0, -1, -1, {0, 0, 0}};
  const PetscInt nb = sph->nbodies, dim = sph->dim;
  PetscReal      lo[SPH_MAX_BODIES][3], hi[SPH_MAX_BODIES][3];
  PetscBool      pair[SPH_MAX_BODIES][SPH_MAX_BODIES];

  PetscFunctionBegin;
  for (PetscInt a = 0; a < nb; a++) {
    SPHBodyRegionBounds_Private(sph, &sph->bodies[a], lo[a], hi[a]);
    for (PetscInt b = 0; b < nb; b++) pair[a][b] = (PetscBool)(a != b);
  }
  for (PetscInt a = 0; a < nb; a++) {
    for (PetscInt k = 0; k < sph->bodies[a].ncut; k++)
      if (sph->bodies[a].cut[k] >= 0) pair[a][sph->bodies[a].cut[k]] = pair[sph->bodies[a].cut[k]][a] = PETSC_FALSE;
  }
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *x = state + (size_t)p * sph->bs;
    const PetscInt   a = body[p];
    for (PetscInt b = 0; b < nb; b++) {
      if (!pair[a][b]) continue;
      const PetscReal tol = 0.01 * PetscMin(sph->bodies[a].dp, sph->bodies[b].dp);
      PetscBool       inbox = PETSC_TRUE;
      for (PetscInt d = 0; d < dim; d++)
        if (x[d] < lo[b][d] - tol || x[d] > hi[b][d] + tol) inbox = PETSC_FALSE;
      if (!inbox) continue;
      PetscReal xx[3] = {x[0], x[1], dim == 3 ? x[2] : 0.0};
      if (!SPHBodyRegionContains_Private(sph, &sph->bodies[b], xx)) continue;
      const PetscReal depth = -SPHBodyRegionSignedDistance_Private(sph, &sph->bodies[b], xx);
      if (depth > tol && depth > worst.depth) {
        worst.depth = depth;
        worst.a     = a;
        worst.b     = b;
        for (PetscInt d = 0; d < 3; d++) worst.x[d] = xx[d];
      }
    }
  }
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_BODY, NULL, NULL, (void **)&body));
  PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_STATE, NULL, NULL, (void **)&state));
  {
    struct {
      double      v;
      PetscMPIInt r;
    } in = {(double)worst.depth, 0}, out;
    PetscCallMPI(MPI_Comm_rank(comm, &in.r));
    PetscCallMPI(MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm));
    if (out.v > 0) {
      PetscReal info[5] = {(PetscReal)worst.a, (PetscReal)worst.b, worst.x[0], worst.x[1], worst.x[2]};
      PetscCallMPI(MPI_Bcast(info, 5, MPIU_REAL, out.r, comm));
      const SPHBody *A = &sph->bodies[(PetscInt)info[0]], *B = &sph->bodies[(PetscInt)info[1]];
      SETERRQ(comm, PETSC_ERR_ARG_WRONG, "bodies %s and %s overlap: a particle of %s at (%g, %g, %g) lies %g m inside %s; move one, or cut it by the other (-%ssubtract %s)", A->name, B->name, A->name, (double)info[2], (double)info[3],
              (double)info[4], (double)out.v, B->name, A->prefix, B->name);
    }
  }
  PetscFunctionReturn(0);
}

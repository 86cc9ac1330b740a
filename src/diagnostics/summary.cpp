/*
   The machine-readable summary of a run (-sph_summary FILE, SPHWriteSummary): JSON with the final
   time, steps, particle counts, conserved quantities, energies, the case's diagnostics (surge front,
   deposit, failure line, probe), the history at the output times and the performance. Written by
   rank 0 under a temporary name and renamed when complete. Its layout is doc/summary.schema.json:
   a change here raises summary_version and the schema's version.
*/
#include "../sph/sphimpl.h"
#include "../io/io.h"
#include <omp.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>
#include <algorithm>
#include <sys/resource.h>

/* Where the bytes go (performance.memory): the solver's arrays by their capacity, the swarm's
   fields by their length, the Verlet step's two rate Vecs, summed over the ranks; what peak RSS
   holds besides (PETSc and MPI, the halo's SF buffers, the allocator, the code itself) is the
   rest. Collective. */
static PetscErrorCode SPHMemoryBreakdown(SPH sph, std::vector<std::pair<const char *, PetscReal>> &rows)
{
  PetscInt                  n;
  std::vector<const char *> fields;
  PetscBool                 verlet;
  auto                      cap = [](const auto &v) { return (PetscReal)(v.capacity() * sizeof(v[0])); };

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
  PetscReal sw_state = 0, sw_other = 0;
  SPHSwarmFields_Private(sph, fields, PETSC_TRUE);
  for (const char *f : fields) {
    PetscInt      bs;
    PetscDataType type;
    size_t        sz;
    void         *data;
    PetscCall(DMSwarmGetField(sph->sw, f, &bs, &type, &data));
    PetscCall(DMSwarmRestoreField(sph->sw, f, &bs, &type, &data));
    PetscCall(PetscDataTypeGetSize(type, &sz));
    if (!strcmp(f, SPH_FIELD_DRIFT)) continue; /* the Verlet rates' row below */
    (strcmp(f, SPH_FIELD_STATE) ? sw_other : sw_state) += (PetscReal)sz * bs * n;
  }
  PetscCall(PetscObjectTypeCompare((PetscObject)sph->ts, TSSPHVERLET, &verlet));
  rows = {{"swarm_state", sw_state},
          {"swarm_other_fields", sw_other},
          {"stage_state_X", cap(sph->X)},
          {"derived_D", cap(sph->D)},
          {"pair_records_Q", (PetscReal)sizeof(PetscReal) * std::max(sph->qcap_peak, sph->Q.capacity())}, /* an output releases Q */
          {"mass_h_body", cap(sph->M) + cap(sph->H) + cap(sph->B)},
          {"neighbour_lists", cap(sph->nbr_off) + cap(sph->nbr_idx)},
          {"wall_sublists", cap(sph->nbr_woff) + cap(sph->nbr_widx)},
          {"cell_grid", cap(sph->cell_off) + cap(sph->cell_idx) + cap(sph->tmpi) + cap(sph->keys)},
          {"skin_positions_X0", cap(sph->X0)},
          {"solid_extras", cap(sph->Ug) + cap(sph->Gv)},
          {"verlet_rates", verlet ? (PetscReal)sizeof(PetscReal) * (sph->bs - sph->dim) * n : 0.0}}; /* F_d from the density on (bs - 2 dim), F dv/dt alone (dim) */
  std::vector<PetscReal> loc(rows.size()), glob(rows.size());
  for (size_t k = 0; k < rows.size(); k++) loc[k] = rows[k].second;
  PetscCall(MPIU_Allreduce(loc.data(), glob.data(), (PetscMPIInt)rows.size(), MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sph)));
  for (size_t k = 0; k < rows.size(); k++) rows[k].second = glob[k];
  PetscFunctionReturn(0);
}

PetscErrorCode SPHWriteSummary(SPH sph, const char file[])
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sph);
  SPHDiagnostics dg;
  PetscMPIInt    rank, size;
  PetscLogDouble now;
  PetscReal      front = 0;
  PetscInt64     pairs = 0, pairs_once = 0, calls = sph->rhs_calls;
  struct rusage  ru;
  PetscReal      rss = 0, grss = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(SPHGetDiagnostics(sph, &dg));
  PetscCall(SPHPrepareStep_Private(sph));
  if (dg.nmoving) PetscCall(SPHComputeFront(sph, 0, &front));
  PetscCallMPI(MPI_Allreduce(&sph->pairs, &pairs, 1, MPIU_INT64, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(&sph->pairs_once, &pairs_once, 1, MPIU_INT64, MPI_SUM, comm));
  getrusage(RUSAGE_SELF, &ru);
  rss = (PetscReal)ru.ru_maxrss * 1024.0;
  PetscCall(MPIU_Allreduce(&rss, &grss, 1, MPIU_REAL, MPIU_SUM, comm));
  std::vector<std::pair<const char *, PetscReal>> mem;
  PetscCall(SPHMemoryBreakdown(sph, mem));
  PetscCall(PetscTime(&now));
  const PetscReal wall = (PetscReal)(now - sph->wall_start);
  SPHDeposit     dep = {0, 0, 0, 0, NULL, 0, 0, 0};
  SPHFailureLine fl  = {0, 0, 0, 0, NULL, 0};
  PetscReal      sratio = NAN, srmin = NAN, simax = NAN;
  PetscInt       siso = 0;
  if (sph->has_solid) {
    /* columns one particle spacing wide, deposits counted from 2 mm (REFERENCES.md 3) or one spacing */
    const PetscReal dpmin = SPHSolidSpacing_Private(sph);
    PetscCall(SPHComputeDeposit(sph, dpmin, PetscMax(0.002, dpmin), &dep));
    PetscCall(SPHComputeFailureLine(sph, dpmin, sph->failure_eps, &fl));
    PetscCall(SPHComputeSolidStructure(sph, &sratio, &siso));
    srmin = sratio;
    simax = siso;
    for (size_t i = 0; i < sph->history.size(); i += SPH_HISTORY_RECORD) { /* the extremes over the output times */
      if (sph->history[i + 5] == sph->history[i + 5]) srmin = PetscMin(srmin, sph->history[i + 5]);
      if (sph->history[i + 6] == sph->history[i + 6]) simax = PetscMax(simax, sph->history[i + 6]);
    }
  }
  std::vector<PetscInt64> bylevel; /* refinement: the particles of each level */
  if (sph->refine) {
    PetscInt  n, top = 0, gtop;
    PetscInt *level;
    PetscCall(DMSwarmGetLocalSize(sph->sw, &n));
    PetscCall(DMSwarmGetField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
    for (PetscInt p = 0; p < n; p++) top = PetscMax(top, level[p]);
    PetscCall(MPIU_Allreduce(&top, &gtop, 1, MPIU_INT, MPI_MAX, comm));
    std::vector<PetscInt64> cnt(gtop + 1, 0);
    bylevel.assign(gtop + 1, 0);
    for (PetscInt p = 0; p < n; p++) cnt[level[p]]++;
    PetscCall(DMSwarmRestoreField(sph->sw, SPH_FIELD_LEVEL, NULL, NULL, (void **)&level));
    PetscCallMPI(MPI_Allreduce(cnt.data(), bylevel.data(), (PetscMPIInt)cnt.size(), MPIU_INT64, MPI_SUM, comm));
  }
  PetscCall(SPHMakeParentDirectory_Private(comm, file));
  if (rank == 0) {
    char  tmp[PETSC_MAX_PATH_LEN + 8];
    FILE *fp;
    PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", file));
    fp = fopen(tmp, "w");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "-sph_summary: cannot write %s", tmp);
    fprintf(fp, "{\n  \"gsph_version\": \"%d.%d.%d\",\n  \"summary_version\": 1,\n  \"dim\": %d,\n  \"ranks\": %d,\n  \"threads\": %d,\n", GSPH_VERSION_MAJOR, GSPH_VERSION_MINOR, GSPH_VERSION_PATCH, (int)sph->dim, size, omp_get_max_threads());
    fprintf(fp, "  \"final_time\": %.17g,\n  \"steps\": %d,\n  \"particles\": %d,\n  \"moving_particles\": %d,\n", (double)sph->time, (int)sph->step, (int)dg.nglobal, (int)dg.nmoving);
    fprintf(fp, "  \"mass_initial\": %.17g,\n  \"mass\": %.17g,\n  \"mass_relative_change\": %.6e,\n", (double)sph->mass0, (double)dg.mass, sph->mass0 > 0 ? (double)((dg.mass - sph->mass0) / sph->mass0) : 0.0);
    fprintf(fp, "  \"kinetic_energy\": %.17g,\n  \"potential_energy\": %.17g,\n  \"max_speed\": %.17g,\n", (double)dg.kinetic, (double)dg.potential, (double)dg.max_speed);
    fprintf(fp, "  \"momentum\": [%.17g, %.17g, %.17g],\n  \"max_position\": [%.17g, %.17g, %.17g],\n", (double)dg.momentum[0], (double)dg.momentum[1], (double)dg.momentum[2], (double)dg.max_x[0], (double)dg.max_x[1], (double)dg.max_x[2]);
    fprintf(fp, "  \"front\": %.17g,\n  \"wall_violations\": %d,\n", (double)front, (int)sph->wall_violations);
    if (sph->has_solid) {
      fprintf(fp, "  \"deposit\": {\"dx\": %.10g, \"floor\": %.10g, \"runout\": %.10g, \"core_height\": %.10g, \"max_height\": %.10g, \"profile_x\": [", (double)dep.dx, (double)dep.floor, (double)dep.runout, (double)dep.core_height, (double)dep.max_height);
      for (PetscInt c = 0; c < dep.ncol; c++) fprintf(fp, "%s%.6g", c ? ", " : "", (double)(dep.x0 + (c + 0.5) * dep.dx));
      fprintf(fp, "], \"profile_h\": [");
      for (PetscInt c = 0; c < dep.ncol; c++) fprintf(fp, "%s%.6g", c ? ", " : "", (double)dep.profile_h[c]);
      fprintf(fp, "]},\n");
      char angle[32] = "null"; /* JSON has no NaN */
      if (fl.angle_deg == fl.angle_deg) PetscCall(PetscSNPrintf(angle, sizeof(angle), "%.10g", (double)fl.angle_deg));
      fprintf(fp, "  \"failure_line\": {\"plastic_strain_threshold\": %.6g, \"dx\": %.10g, \"angle_deg\": %s, \"row_z\": [", (double)fl.eps, (double)fl.dx, angle);
      PetscInt cnt = 0;
      for (PetscInt r = 0; r < fl.nrow; r++)
        if (fl.x[r] == fl.x[r]) fprintf(fp, "%s%.6g", cnt++ ? ", " : "", (double)((r + 0.5) * fl.dx));
      fprintf(fp, "], \"row_x\": [");
      cnt = 0;
      for (PetscInt r = 0; r < fl.nrow; r++)
        if (fl.x[r] == fl.x[r]) fprintf(fp, "%s%.6g", cnt++ ? ", " : "", (double)fl.x[r]);
      fprintf(fp, "]},\n");
      fprintf(fp, "  \"solid_structure\": {\"min_pair_distance\": %.10g, \"isolated\": %d, \"min_pair_distance_over_run\": %.10g, \"max_isolated_over_run\": %d},\n", (double)sratio, (int)siso, (double)srmin, (int)simax);
    }
    {
      static const char *hname[SPH_HISTORY_RECORD] = {"time", "kinetic_energy", "potential_energy", "front", "failure_angle_deg", "solid_min_pair_distance", "solid_isolated"};
      fprintf(fp, "  \"history\": {");
      for (PetscInt c = 0; c < SPH_HISTORY_RECORD; c++) {
        if (c >= 4 && !sph->has_solid) continue; /* no failure line or solid structure without solids */
        fprintf(fp, "%s\"%s\": [", c ? ", " : "", hname[c]);
        for (size_t i = 0; i < sph->history.size(); i += SPH_HISTORY_RECORD) {
          const double v = (double)sph->history[i + c];
          if (v == v) fprintf(fp, "%s%.10g", i ? ", " : "", v);
          else fprintf(fp, "%snull", i ? ", " : ""); /* JSON has no NaN */
        }
        fprintf(fp, "]");
      }
      fprintf(fp, "},\n");
    }
    if (sph->fos_result > 0) {
      fprintf(fp, "  \"factor_of_safety\": {\"F\": %.10g, \"lower\": %.10g, \"upper\": %.10g, \"tolerance\": %.6g, \"criterion\": \"displacement\", \"control_point\": [%.10g, %.10g, %.10g], \"displacement_limit\": %.10g, \"creep_limit\": %.10g, \"trials\": [", (double)sph->fos_result,
              (double)sph->fos_lower, (double)sph->fos_upper, (double)sph->fos_tolerance, (double)sph->fos_point[0], (double)sph->fos_point[1], (double)sph->fos_point[2], (double)sph->fos_displacement, (double)sph->fos_creep);
      for (size_t k = 0; k < sph->fos_trial_F.size(); k++)
        fprintf(fp, "%s{\"F\": %.10g, \"failed\": %s, \"displacement\": %.10g, \"creep\": %.10g}", k ? ", " : "", (double)sph->fos_trial_F[k], sph->fos_trial_failed[k] ? "true" : "false", (double)sph->fos_trial_disp[k], (double)sph->fos_trial_creep[k]);
      fprintf(fp, "]},\n");
    }
    if (sph->strength_factor != 1) fprintf(fp, "  \"strength_reduction\": %.10g,\n", (double)sph->strength_factor);
    if (sph->kinetic_damping) fprintf(fp, "  \"kinetic_damping_resets\": %d,\n", (int)sph->nresets);
    if (sph->refine) {
      fprintf(fp, "  \"refinement\": {\"pattern\": \"%s\", \"daughters\": %d, \"epsilon\": %.10g, \"alpha\": %.10g, \"splits\": %lld, \"split_steps\": %d, \"merges\": %lld, \"particles_by_level\": [", sph->refine_pattern->name, (int)sph->refine_pattern->M, (double)sph->refine_eps, (double)sph->refine_alpha, (long long)sph->refine_splits, (int)sph->refine_events, (long long)sph->refine_merges);
      for (size_t l = 0; l < bylevel.size(); l++) fprintf(fp, "%s%lld", l ? ", " : "", (long long)bylevel[l]);
      fprintf(fp, "]},\n");
    }
    if (sph->probe_set) {
      const PetscInt   ns = (PetscInt)(sph->probe_history.size() / 4);
      const PetscReal *ph = sph->probe_history.data();
      std::vector<PetscReal> tt(ns);
      for (PetscInt k = 0; k < ns; k++) tt[k] = ph[4 * k];
      fprintf(fp, "  \"probe\": {\"id\": %lld, \"x0\": [%.17g, %.17g, %.17g], \"samples\": %d, \"displacement\": [%.17g, %.17g, %.17g], \"oscillation\": [", (long long)sph->probe_id, (double)sph->probe_x0[0], (double)sph->probe_x0[1], (double)sph->probe_x0[2], (int)ns,
              ns ? (double)ph[4 * (ns - 1) + 1] : 0.0, ns ? (double)ph[4 * (ns - 1) + 2] : 0.0, ns ? (double)ph[4 * (ns - 1) + 3] : 0.0);
      for (PetscInt d = 0; d < sph->dim; d++) {
        SPHOscillation osc;
        PetscCall(SPHAnalyzeOscillation(ns, tt.data(), ph + 1 + d, 4, &osc));
        fprintf(fp, "%s{\"period\": %.10g, \"mean\": %.10g, \"amplitude\": %.10g, \"maxima\": %d, \"minima\": %d}", d ? ", " : "", (double)osc.period, (double)osc.mean, (double)osc.amplitude, (int)osc.nmax, (int)osc.nmin);
      }
      fprintf(fp, "], \"history\": {\"time\": [");
      /* the summary keeps at most about 2000 samples of the per-step record */
      const PetscInt every = PetscMax(1, ns / 2000);
      for (PetscInt k = 0; k < ns; k += every) fprintf(fp, "%s%.10g", k ? ", " : "", (double)ph[4 * k]);
      for (PetscInt d = 0; d < sph->dim; d++) {
        fprintf(fp, "], \"u%c\": [", "xyz"[d]);
        for (PetscInt k = 0; k < ns; k += every) fprintf(fp, "%s%.10g", k ? ", " : "", (double)ph[4 * k + 1 + d]);
      }
      fprintf(fp, "]}},\n");
    }
    PetscCall(SPHRigidWriteSummary_Private(sph, fp));
    fprintf(fp, "  \"performance\": {\"wall_time\": %.6g, \"rhs_evaluations\": %lld, \"pair_interactions\": %lld, \"pair_interactions_once\": %lld, \"particle_steps_per_second\": %.6g, \"pair_interactions_per_second\": %.6g, \"peak_rss_bytes\": %.6g, \"memory_per_particle_bytes\": %.6g, \"rebuilds\": %d,\n    \"memory\": {", (double)wall, (long long)calls,
            (long long)pairs, (long long)pairs_once, wall > 0 ? (double)dg.nglobal * (double)sph->step / (double)wall : 0.0, wall > 0 ? (double)pairs / (double)wall : 0.0, (double)grss, dg.nglobal ? (double)grss / dg.nglobal : 0.0, (int)sph->nrebuild);
    PetscReal accounted = 0;
    for (const auto &r : mem) {
      fprintf(fp, "\"%s\": %.6g, ", r.first, (double)r.second);
      accounted += r.second;
    }
    fprintf(fp, "\"accounted\": %.6g, \"rest_of_peak_rss\": %.6g}}\n}\n", (double)accounted, (double)(grss - accounted));
    PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "-sph_summary: writing %s failed", tmp);
    PetscCheck(rename(tmp, file) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "-sph_summary: cannot rename %s to %s", tmp, file);
  }
  PetscCall(SPHDepositDestroy(&dep));
  PetscCall(SPHFailureLineDestroy(&fl));
  PetscFunctionReturn(0);
}

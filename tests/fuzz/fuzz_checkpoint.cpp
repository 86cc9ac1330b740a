/* Fuzz target: the checkpoint reader (-sph_restart FILE, src/io/checkpoint.cpp). The input is the
   file; a case of the same bodies reads it through SPHSetUp (the checksum trailer, the HDF5 file,
   the compatibility and value checks). Inputs naming the soil case's bodies ("bars,box") are read
   by the aluminium-bar case, the others by the dam break. The seeds are checkpoints of both cases
   in format 4 and format 3 (without the trailer, so that mutations reach the HDF5 reading). */
#include "fuzz_common.h"
#include <cstring>

static const char kFluid[] = "-sph_dim 2 -sph_domain_lower -0.05,-0.05 -sph_domain_upper 0.64,0.7 -sph_gravity 0,-9.81 -sph_dp 0.0146 -sph_end_time 1 "
                             "-sph_bodies water,tank -water_lower 0,0 -water_upper 0.146,0.292 -water_density 1000 -water_sound_speed 20 -water_hydrostatic "
                             "-tank_type wall -tank_shape tank -tank_lower 0,0 -tank_upper 0.584,0.6 -tank_density 1000 -sph_output_interval 0 -sph_monitor 0";
static const char kSoil[] = "-sph_dim 2 -sph_domain_lower -0.04,-0.04 -sph_domain_upper 0.54,0.2 -sph_gravity 0,-9.81 -sph_dp 0.01 -sph_h_factor 1.2 -sph_end_time 1 "
                            "-sph_bodies bars,box -bars_type solid -bars_material druckerprager -bars_lower 0,0 -bars_upper 0.2,0.1 -bars_density 2650 "
                            "-bars_bulk_modulus 0.7e6 -bars_poisson_ratio 0.3 -bars_cohesion 0 -bars_friction_angle 19.8 -box_type wall -box_shape tank "
                            "-box_lower 0,0 -box_upper 0.5,0.15 -box_density 2650 -sph_output_interval 0 -sph_monitor 0";

extern "C" int LLVMFuzzerInitialize(int *, char ***)
{
  FuzzInitialize();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  const std::string path = FuzzWrite("checkpoint", data, size);
  const bool        soil = memmem(data, size, "bars,box", 8) != NULL;
  FuzzOptions       opts(soil ? kSoil : kFluid);
  SPH               sph = NULL;
  if (PetscOptionsSetValue(opts.get(), "-sph_restart", path.c_str())) abort();
  if (!SPHCreate(PETSC_COMM_SELF, &sph)) {
    if (!SPHSetFromOptions(sph)) (void)SPHSetUp(sph);
    (void)SPHDestroy(&sph);
  }
  return 0;
}

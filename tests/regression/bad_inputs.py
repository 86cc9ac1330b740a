"""The catalogue of bad inputs of test_bad_input (tests/regression/gsph_tests.py).

cases(A, d, ck) builds it: a list of (arguments, expected text, ranks). Every entry is a run of gsph
pointed at the existing output directory d (a valid earlier run, with checkpoints); it must exit
with status 1, print exactly one error line that contains the expected text (which names the option
or the file), and leave d byte for byte as it was. ck holds the valid checkpoints the restart
entries start from (a 2D fluid one in d, a 2D soil one and a 3D one elsewhere). The damaged inputs
(YAML files, STL files, checkpoints) are written under A.work, never in d.

Groups: unknown and misspelled options (command line and YAML keys), values that do not parse or
are out of range (not finite, negative counts, wrong array sizes, empty strings), body options,
solids, geometry (polygons, STL files, shapes outside the domain, overlaps, bad body lists), case
files (empty, unparsable, unknown keys, sections of bodies not listed), restart files (missing,
not HDF5, truncated, bit-flipped, of another case: bodies, dimension, spacing, smoothing length,
material; an end time or step count before the checkpoint's; damaged files of the older format
without a checksum).
"""
import os
import shutil
import struct

import h5py
import numpy as np


def trailer_hash(data):
    """The 64-bit hash of GSPH's checkpoint trailer (src/io/files.cpp), written independently:
    1 MiB blocks, 8-byte little-endian words, each multiplied in and rotated, SplitMix64 finaliser."""
    M = (1 << 64) - 1
    k1, k2 = 0x9e3779b97f4a7c15, 0xc2b2ae3d27d4eb4f
    h = 0x6a09e667f3bcc908
    for b0 in range(0, len(data), 1 << 20):
        blk = data[b0:b0 + (1 << 20)]
        n = len(blk)
        nw = n // 8
        for (w,) in struct.iter_unpack("<Q", blk[:8 * nw]):
            h ^= (w * k1) & M
            h = ((((h << 31) | (h >> 33)) & M) * k2) & M
        if n % 8:
            w = int.from_bytes(blk[8 * nw:], "little")
            h ^= ((w ^ (n - 8 * nw)) * k1) & M
            h = ((((h << 31) | (h >> 33)) & M) * k2) & M
        h ^= h >> 30
        h = (h * 0xbf58476d1ce4e5b9) & M
        h ^= h >> 27
        h = (h * 0x94d049bb133111eb) & M
        h ^= h >> 31
    return h


def strip_trailer(path):
    with open(path, "rb") as fp:
        data = fp.read()
    if data[-8:] == b"GSPHEND1" and data[-32:-24] == b"GSPHSUM1":
        data = data[:-32]
    with open(path, "wb") as fp:
        fp.write(data)


def add_trailer(path):
    with open(path, "rb") as fp:
        data = fp.read()
    with open(path, "ab") as fp:
        fp.write(b"GSPHSUM1" + struct.pack("<QQ", len(data), trailer_hash(data)) + b"GSPHEND1")


def chunk_offset(path, dataset):
    with h5py.File(path, "r") as h:
        ds = h[dataset]
        off = ds.id.get_offset()
        if off is None:
            off = ds.id.get_chunk_info(0).byte_offset
        return off, ds.id.get_storage_size()


def cases(A, d, ck, case):
    W = A.work
    cases = []

    def add(args, want, ranks=1):
        cases.append((list(args), want, ranks))

    def path(name):
        return os.path.join(W, "bad_inputs", name)

    os.makedirs(path(""), exist_ok=True)
    out = ["-sph_output_dir", d]
    c = case("dambreak2d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "3"] + out
    a = case("aluminium_bars2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "3"] + out
    sl = case("slope2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "3"] + out
    pr = case("dambreak_pier3d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "3"] + out
    em = case("embankment3d.yaml") + ["-sph_dp", "0.04", "-sph_max_steps", "3"] + out
    c3 = case("dambreak3d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "3"] + out

    # -- unknown and misspelled options: named, with the nearest known option --------------------
    for opt, val, want in [("-sph_end_tme", "1", "-sph_end_tme 1 (did you mean -sph_end_time?)"), ("-watr_density", "1000", "-watr_density 1000 (did you mean -water_density?)"),
                           ("-sph_cfll", "0.3", "did you mean -sph_cfl?"), ("-sph_outputdir", "x", "did you mean -sph_output_dir?"),
                           ("-sph_monitorr", "5", "did you mean -sph_monitor?"), ("-water_sound_sped", "20", "did you mean -water_sound_speed?"),
                           ("-tank_wall_slip_", "freeslip", "did you mean -tank_wall_slip?"), ("-ts_tpye", "rk", "-ts_tpye rk (did you mean -ts_type?)"),
                           ("-rock_density", "2000", "-rock_density 2000 (no body, cutting shape or solver reads options with the prefix rock_)"),
                           ("-water_radius", "0.1", "-water_radius 0.1"), ("-sph_dimension", "2", "-sph_dimension"), ("-log_veiw", None, "did you mean -log_view?"),
                           ("--sph_end_tme", "1", "-sph_end_tme"), ("-sph_probee", "0.1,0.1", "did you mean -sph_probe?")]:
        add(c + [opt] + ([val] if val is not None else []), want)
    add(c + ["-ts_type", "rk", "-ts_rk_tpye", "3"], "did you mean -ts_rk_type?")
    add(c + ["-sph_end_tme", "1", "-watr_density", "3"], "unknown options ")
    add(a + ["-bars_frictionangle", "30"], "did you mean -bars_friction_angle?")
    add(pr + ["-pier_scal", "0.001"], "did you mean -pier_scale?")
    add(sl + ["-soil_verticess", "0,0,1,0,1,1"], "did you mean -soil_vertices?")
    add(c + ["-sph_options_strict", "maybe"], "-sph_options_strict maybe")
    add(c + ["-sph_end_tme", "1"], "-sph_end_tme", 2)

    # -- values: do not parse, not finite, out of range, wrong sizes, empty ----------------------
    for opt, vals in [("-sph_end_time", ["0", "-1", "inf", "nan", "abc", "1e400"]), ("-sph_max_steps", ["-1", "1.5", "abc", "99999999999"]),
                      ("-sph_cfl", ["0", "1.5", "nan", "-0.1"]), ("-sph_cfl_force", ["0", "2"]), ("-sph_dt", ["0", "-1", "inf"]), ("-sph_dt_max", ["0", "nan"]),
                      ("-sph_output_interval", ["nan", "inf", "abc"]), ("-sph_monitor", ["-5", "abc"]), ("-sph_checkpoint_interval", ["-1", "1.5"]),
                      ("-sph_sort_interval", ["0"]), ("-sph_skin", ["0", "2"]), ("-sph_partition_rebalance_threshold", ["0.5"]), ("-sph_delta", ["2", "-1"]),
                      ("-sph_av_alpha", ["-1", "inf"]), ("-sph_av_beta", ["-1"]), ("-sph_dim", ["4", "1", "abc"]), ("-sph_dp", ["0", "-1", "1e308", "inf"]),
                      ("-sph_h_factor", ["0", "1e308", "inf", "20"]), ("-sph_kernel_type", ["bogus"]), ("-sph_damping_coefficient", ["-1"]),
                      ("-sph_damping_end_time", ["-1"]), ("-sph_gradient_correction", ["maybe"]), ("-sph_av_expansion", ["2"]), ("-sph_artificial_stress_n", ["0"]),
                      ("-sph_hourglass", ["20"]), ("-sph_output_format", ["vtx", "vtk,vtx"])]:
        for v in vals:
            add(c + [opt, v], opt + " " + {"1e308": "1e+308"}.get(v, v))
    add(c + ["-sph_end_time"], "-sph_end_time needs a value")
    add(c + ["-sph_cfl"], "-sph_cfl needs a value")
    add(c + ["-sph_domain_lower", "-0.05,-0.05,0"], "-sph_domain_lower -0.05,-0.05,0 has more than the 2 values")
    add(c + ["-sph_domain_lower", "-0.05"], "-sph_domain_lower has 1 values")
    add(c + ["-sph_domain_lower", "-0.05,abc"], "-sph_domain_lower -0.05,abc is not a list of numbers")
    add(c + ["-sph_domain_lower", "-inf,-0.05"], "-sph_domain_lower -inf,-0.05: value 0 is not a finite number")
    add(c + ["-sph_domain_upper", "0.64,-0.1"], "-sph_domain_upper[1] -0.1 is not above")
    add(c + ["-sph_gravity", "0,-9.81,0"], "-sph_gravity 0,-9.81,0 has more than the 2 values")
    add(c + ["-sph_gravity", "-9.81"], "-sph_gravity has 1 values")
    add(c + ["-sph_gravity", "0,inf"], "-sph_gravity 0,inf: value 1 is not a finite number")
    add(c + ["-sph_gravity", "nan,0"], "-sph_gravity nan,0: value 0 is not a finite number")
    add(c + ["-sph_gravity", "0,-1e300"], "check -sph_gravity")
    add(c + ["-sph_output_dir", ""], "-sph_output_dir is empty")
    with open(path("a_file"), "w") as fp:
        fp.write("not a directory\n")
    add(c + ["-sph_output_interval", "0.01", "-sph_output_dir", path("a_file")], "-sph_output_dir " + path("a_file"))
    add(c + ["-sph_output_interval", "0.01", "-sph_output_dir", path("a_file") + "/sub"], "is not a directory")
    add(c + ["-sph_restart", ""], "-sph_restart is empty")
    add(c + ["-sph_summary", ""], "-sph_summary is empty")
    add(c + ["-sph_output_format", ""], "-sph_output_format")
    add(c + ["-ts_type", "beuler"], "-ts_type beuler is not an explicit integrator")
    add(c + ["-ts_type", "theta"], "-ts_type theta is not an explicit integrator")
    add(c + ["-ts_type", "bogus_integrator"], "bogus_integrator")
    # TS options GSPH sets itself: -ts_max_time below the end time made every TSSolve return at once
    # and the step loop spin for ever; the others were silently overridden
    add(c + ["-ts_max_time", "0.001"], "-ts_max_time 0.001: GSPH sets the TS's steps itself and does not use this option; use -sph_end_time")
    add(c + ["-ts_max_steps", "800"], "-ts_max_steps 800: GSPH sets the TS's steps itself and does not use this option; use -sph_max_steps")
    add(c + ["-ts_dt", "1e-5"], "-ts_dt 1e-5: GSPH sets the TS's steps itself and does not use this option; use -sph_dt")
    add(c + ["-ts_type", "rk", "-ts_adapt_type", "basic"], "-ts_adapt_type basic: GSPH sets the TS's steps itself")
    add(c + ["-sph_max_steps", "-1"], "-sph_max_steps -1", 2)

    # -- bodies: fluid, wall ------------------------------------------------------------------------
    for opt, v in [("-water_density", "-5"), ("-water_density", "0"), ("-water_density", "inf"), ("-water_density", "abc"), ("-water_sound_speed", "0"), ("-water_sound_speed", "inf"),
                   ("-water_sound_speed", "nan"), ("-water_tait_gamma", "0.5"), ("-water_dp", "-0.01"), ("-water_h_factor", "0"), ("-water_type", "bogus"),
                   ("-water_material", "honey"), ("-water_shape", "bogus_shape"), ("-water_hydrostatic", "maybe"), ("-tank_wall_slip", "sticky"), ("-tank_layers", "-5"),
                   ("-tank_layers", "0"), ("-tank_layers", "1000"), ("-tank_layers", "1.5"), ("-tank_density", "0"), ("-tank_open_top", "maybe"), ("-tank_type", "gas")]:
        add(c + [opt, v], opt + " " + v)
    add(c + ["-tank_wall_slip", ""], "-tank_wall_slip (no value) is not one of noslip, freeslip")
    add(c + ["-sph_kernel_type", ""], "-sph_kernel_type (no value) is not one of cubic, wendlandc2")
    add(c + ["-water_velocity", "1,2,3"], "-water_velocity 1,2,3 has more than the 2 values")
    add(c + ["-water_velocity", "1"], "-water_velocity has 1 values")
    add(c + ["-water_velocity", "nan,0"], "-water_velocity nan,0: value 0 is not a finite number")
    add(c + ["-water_velocity", "30,0"], "-water_velocity| 30")
    add(c + ["-water_upper", "0.146,0.9"], "outside the domain")
    add(c + ["-water_lower", "0.2,0"], "-water_upper[0] 0.146 is not above -water_lower[0] 0.2")
    add(c + ["-water_lower", "-0.01,0"], "bodies water and tank overlap")
    add(case("dambreak2d.yaml") + ["-sph_output_dir", d, "-water_sound_speed", "0"], "-water_sound_speed 0")

    # -- solids ---------------------------------------------------------------------------------
    for opt, v in [("-bars_friction_angle", "95"), ("-bars_friction_angle", "-1"), ("-bars_dilatancy_angle", "30"), ("-bars_cohesion", "-5"), ("-bars_poisson_ratio", "0.5"),
                   ("-bars_bulk_modulus", "0"), ("-bars_k0", "-1"), ("-bars_k0", "inf"), ("-bars_poisson_ratio", "nan"), ("-bars_cohesion", "inf"), ("-bars_geostatic", "maybe"),
                   ("-sph_artificial_stress", "2"), ("-sph_hourglass", "-0.5"), ("-sph_failure_plastic_strain", "-0.1")]:
        add(a + [opt, v], opt + " " + v)
    add(a + ["-bars_youngs_modulus", "1e6"], "give exactly two")
    add(a + ["-bars_material", "clay"], "clay")
    add(a + ["-bars_material", "fluid"], "-bars_material fluid is not a solid material")
    add(a + ["-sph_probe", "0.1"], "-sph_probe has 1 values")
    add(a + ["-bars_fixed", "-bars_velocity", "0.1,0"], "-bars_velocity[0] is 0.1")
    for drop, want in [("  material: druckerprager\n", "without a material"), ("  cohesion: 0\n", "-bars_cohesion"), ("  friction_angle: 19.8\n", "-bars_friction_angle")]:
        f = path("soil_missing_%d.yaml" % len(cases))
        with open(os.path.join(A.examples, "aluminium_bars2d.yaml")) as fp:
            text = fp.read()
        if drop not in text:
            raise RuntimeError("test set-up: %r not in aluminium_bars2d.yaml" % drop)
        with open(f, "w") as fp:
            fp.write(text.replace(drop, ""))
        add(["-options_file_yaml", f, "-sph_dp", "0.01"] + out, want)

    # -- geometry ---------------------------------------------------------------------------------
    def stl(name, tris):
        p = path(name)
        with open(p, "w") as fp:
            fp.write("solid t\n")
            for t in tris:
                fp.write("facet normal 0 0 0\nouter loop\n" + "".join("vertex %g %g %g\n" % v for v in t) + "endloop\nendfacet\n")
            fp.write("endsolid t\n")
        return p

    def cube(o):
        v = [(o[0] + (i & 1), o[1] + ((i >> 1) & 1), o[2] + ((i >> 2) & 1)) for i in range(8)]
        quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
        return [(v[p], v[q], v[r]) for p, q, r, s in quads] + [(v[p], v[r], v[s]) for p, q, r, s in quads]

    open_box = stl("open_box.stl", cube((0, 0, 0))[:-2])
    nonmanifold = stl("nonmanifold.stl", cube((0, 0, 0)) + cube((1, 1, 0)))
    with open(path("garbage.stl"), "wb") as fp:
        fp.write(bytes(range(256)) * 3)
    cases_geo = [
        (sl + ["-soil_vertices", "0,0,0.8,0,0,0.2,0.8,0.2"], "of the polygon intersect at (0.4, 0.1)"),
        (sl + ["-soil_vertices", "0,0,0.8,0"], "-soil_vertices has 4 values"),
        (sl + ["-soil_vertices", "0,0,0.4,0,0.8,0"], "-soil_vertices: "),
        (sl + ["-soil_vertices", "0,0,0.9,0,0.9,0.2"], "body soil lies outside the domain"),
        (sl + ["-soil_vertices", "0,0,0.8,nan,0,0.2"], "-soil_vertices 0,0,0.8,nan,0,0.2: value 3 is not a finite number"),
        (sl + ["-soil_shape", "extrusion"], "-soil_shape extrusion is 3D"),
        (sl + ["-soil_shape", "sphere", "-soil_center", "0.4,0.1"], "-soil_shape sphere needs -soil_radius"),
        (sl + ["-soil_shape", "sphere", "-soil_center", "0.4,0.1", "-soil_radius", "-1"], "-soil_radius"),
        (sl + ["-soil_shape", "sphere", "-soil_center", "0.4,0.1", "-soil_radius", "inf"], "-soil_radius inf is not a finite number"),
        (sl + ["-soil_shape", "profile", "-soil_profile", "0,0.2,0.8,0.2,0.4,0.04", "-soil_base", "0", "-soil_lattice_origin", "0,0"], "-soil_profile"),
        (sl + ["-soil_subtract", "rock"], "-soil_subtract rock"),
        (sl + ["-soil_subtract", "soil"], "-soil_subtract names the body itself"),
        (sl + ["-soil_shape", "bogus_shape"], "bogus_shape"),
        (sl + ["-sph_shapes", "soil"], "-sph_shapes soil: a body (-sph_bodies) has the same name"),
        (sl + ["-sph_shapes", "cut,cut", "-cut_shape", "sphere", "-cut_center", "0.1,0.2", "-cut_radius", "0.05"], "-sph_shapes lists the shape cut twice"),
        (pr + ["-pier_file", open_box, "-pier_scale", "0.05"], "the surface is not closed: 6 boundary edges"),
        (pr + ["-pier_file", nonmanifold, "-pier_scale", "0.05"], "-pier_file: "),
        (pr + ["-pier_file", path("garbage.stl")], "-pier_file: "),
        (pr + ["-pier_file", os.path.join(W, "no_such.stl")], "-pier_file"),
        (pr + ["-pier_translate", "0.64,0.15,0"], "body pier lies outside the domain"),
        (pr + ["-pier_translate", "0.6,0.15,0"], "bodies tank and pier overlap"),
        (pr + ["-pier_translate", "0.1,0.15,0"], "pier and water overlap"),
        (pr + ["-pier_scale", "0"], "-pier_file: "),
        (pr + ["-pier_scale", "inf"], "-pier_scale inf is not a finite number"),
        (em + ["-soil_subtract", ""], "overlap: a particle of"),
        (em + ["-ground_file", os.path.join(W, "no_such_ground.txt")], "-ground_file"),
        (em + ["-ground_file", path("garbage.stl")], "-ground_file"),
        (em + ["-soil_shape", "polygon"], "-soil_shape polygon is 2D"),
        (em + ["-soil_extrusion_axis", "w"], "-soil_extrusion_axis"),
        (em + ["-soil_extrusion_range", "0.5,0.1"], "-soil_extrusion_range"),
        (c + ["-sph_bodies", "water,tank,water"], "lists the body water twice"),
        (c + ["-sph_bodies", "tank"], "every body is a wall"),
        (c + ["-sph_bodies", "water,wa-ter"], "-sph_bodies: the body name wa-ter has a character"),
        (c + ["-sph_bodies", ",".join("b%d" % k for k in range(40))], "-sph_bodies"),
        (c3 + ["-water_velocity", "0,0"], "-water_velocity has 2 values, -sph_dim is 3"),
        (c3 + ["-sph_gravity", "0,-9.81"], "-sph_gravity has 2 values, -sph_dim is 3"),
    ]
    for args, want in cases_geo:
        add(args, want)

    # -- periodic sides, factor of safety, damping, initial bending mode -----------------------------
    isl = case("infinite_slope2d.yaml") + ["-sph_max_steps", "3"] + out
    pl = case("oscillating_plate2d.yaml") + ["-sph_max_steps", "3"] + out
    vc = case("vertical_cut2d.yaml") + ["-sph_max_steps", "3"] + out
    for args, want in [
        (isl + ["-sph_periodic", "q"], "-sph_periodic q: give directions among x, y"),
        (isl + ["-sph_periodic", "x,x"], "-sph_periodic x,x: direction x given twice"),
        (isl + ["-sph_periodic", "z"], "-sph_periodic z"),
        (isl + ["-sph_domain_upper", "0.1,1.5", "-soil_upper", "0.1,1", "-base_upper", "0.1,0"], "-sph_periodic x: the period 0.1 m"),
        (isl + ["-sph_domain_upper", "1.02,1.5", "-soil_upper", "1.02,1", "-base_upper", "1.02,0"], "body soil spans the periodic direction x: the period 1.02 m must hold a whole number"),
        (isl + ["-sph_fos", "-sph_fos_bracket", "1.8,1.2"], "-sph_fos_bracket 1.8,1.2 is inverted"),
        (isl + ["-sph_fos", "-sph_fos_bracket", "-1,1.2"], "-sph_fos_bracket -1.,1.2: both factors must be finite and > 0"),
        (isl + ["-sph_fos", "-sph_fos_control_point", "5,5"], "-sph_fos_control_point (5., 5., 0.) lies outside every solid body"),
        (isl + ["-sph_fos", "-sph_fos_tolerance", "-0.1"], "-sph_fos_tolerance"),
        (isl + ["-sph_damping_end_time", "0"], "-sph_kinetic_damping needs -sph_damping_end_time > 0"),
        (isl + ["-sph_fos", "-sph_kinetic_damping", "false"], "-sph_fos: each trial must be brought to equilibrium"),
        (isl + ["-soil_material", "elastic", "-soil_cohesion", "0"], "-soil_cohesion"),
        (vc + ["-sph_fos", "-sph_fos_bracket", "1,2", "-clay_material", "elastic", "-clay_youngs_modulus", "1e7", "-clay_poisson_ratio", "0.3"], "-sph_fos"),
        (pl + ["-plate_mode_length", "-1"], "-plate_mode_length"),
    ]:
        add(args, want)

    # -- dynamic refinement ------------------------------------------------------------------------
    ar = a + ["-bars_refine", "strain", "-bars_refine_threshold", "1e-4"]
    for args, want in [
        (ar + ["-sph_refine_epsilon", "1.2"], "-sph_refine_epsilon 1.2 is outside (0, 1)"),
        (ar + ["-sph_refine_epsilon", "0"], "-sph_refine_epsilon 0. is outside (0, 1)"),
        (ar + ["-sph_refine_alpha", "-0.5"], "-sph_refine_alpha -0.5 is outside (0, 1)"),
        (ar + ["-sph_refine_alpha", "1"], "-sph_refine_alpha 1. is outside (0, 1)"),
        (a + ["-bars_refine", "strain", "-bars_refine_threshold", "-1"], "-bars_refine_threshold -1. must be >= 0"),
        (a + ["-bars_refine", "strain"], "-bars_refine strain needs -bars_refine_threshold"),
        (a + ["-bars_refine", "stress"], "-bars_refine"),
        (ar + ["-sph_refine_pattern", "triangle"], "-sph_refine_pattern triangle: not a refinement pattern in 2D (lattice, hexagonal)"),
        (ar + ["-sph_refine_pattern", "lattice_centre"], "-sph_refine_pattern lattice_centre: not a refinement pattern in 2D"),
        (ar + ["-bars_refine_max_level", "-1"], "-bars_refine_max_level -1 is outside [0, 16]"),
        (ar + ["-bars_refine_min_spacing", "0.02"], "-bars_refine_min_spacing 0.02 m is outside [0, dp = 0.01 m]"),
        (ar + ["-sph_refine_interval", "0"], "-sph_refine_interval 0 must be >= 1"),
        (a + ["-bars_refine", "region"], "-bars_refine region needs -bars_refine_box or -bars_refine_shape"),
        (a + ["-bars_refine", "region", "-bars_refine_box", "0,0,0.1"], "-bars_refine_box has 3 values, it takes 4"),
        (a + ["-bars_refine", "region", "-bars_refine_box", "0.2,0,0.1,0.1"], "-bars_refine_box: the lower corner's x = 0.2 is not below the upper's 0.1"),
        (a + ["-bars_refine", "region", "-bars_refine_shape", "nothing"], "-bars_refine_shape nothing is not a shape of -sph_shapes"),
        (a + ["-bars_refine", "plastic_strain", "-bars_refine_threshold", "0.1", "-bars_material", "elastic", "-sph_options_strict", "0"], "-bars_refine plastic_strain, but its material elastic has no plastic strain"),
        (c + ["-water_refine", "strain", "-water_refine_threshold", "0.1"], "-water_refine strain is for solids"),
        (ar + ["-bars_refine_coarsen_speed", "-0.01"], "-bars_refine_coarsen_speed -0.01 m/s must be >= 0"),
    ]:
        add(args, want)

    # -- moving walls and body forces ---------------------------------------------------------------
    pd = case("paddle2d.yaml") + ["-sph_dp", "0.02", "-sph_max_steps", "3"] + out
    gt = case("hydrostatic_gate2d.yaml") + ["-sph_dp", "0.02", "-sph_max_steps", "3", "-sph_force_interval", "0"] + out
    ic = case("incline_block2d.yaml") + ["-sph_dp", "0.01", "-sph_max_steps", "3", "-sph_force_interval", "0"] + out

    def table(name, text):
        p = path(name)
        with open(p, "w") as fp:
            fp.write(text)
        return p
    for args, want in [
        (pd + ["-paddle_motion", "spin"], "-paddle_motion"),
        (gt + ["-gate_motion", "table"], "-gate_motion table needs -gate_motion_table <file>"),
        (pd + ["-paddle_motion", "table", "-paddle_angular_velocity", "0", "-paddle_motion_table", path("none.csv")], "-paddle_motion_ramp_time is given but -paddle_motion is table"),
        (gt + ["-gate_motion", "table", "-gate_motion_table", path("missing.csv")], "-gate_motion_table"),
        (gt + ["-gate_motion", "table", "-gate_motion_table", table("one_row.csv", "0,0,0,1\n")], "has 1 row(s): a piecewise-linear motion needs at least 2"),
        (gt + ["-gate_motion", "table", "-gate_motion_table", table("unsorted.csv", "0,0,0,1\n0.2,0,0,1\n0.1,0,0,1\n")], "line 3: time 0.1 is not after the previous row's 0.2"),
        (gt + ["-gate_motion", "table", "-gate_motion_table", table("columns.csv", "0,0,0\n0.2,0,0\n")], "line 1: 3 values, expected 4"),
        (gt + ["-gate_motion", "table", "-gate_motion_table", table("text.csv", "t,vx,vy,w\n0,0,0,1\n0.1,x,0,1\n")], "line 3: not a row of numbers"),
        (gt + ["-gate_motion", "table", "-gate_angular_velocity", "1", "-gate_motion_table", table("ok.csv", "0,0,0,1\n0.2,0,0,1\n")], "takes the velocity from -gate_motion_table; leave out -gate_velocity and -gate_angular_velocity"),
        (pd + ["-paddle_motion_ramp_time", "-1"], "-paddle_motion ramp needs -paddle_motion_ramp_time > 0 (s), got -1."),
        (pd + ["-paddle_motion", "constant", "-paddle_motion_ramp_time", "0.1"], "-paddle_motion_ramp_time is given but -paddle_motion is constant"),
        (pd + ["-paddle_rotation_centre", "0.3"], "-paddle_rotation_centre takes 2 values, got 1"),
        (pd + ["-paddle_angular_velocity", "inf"], "-paddle_angular_velocity"),
        (pd + ["-ts_type", "rk"], "-paddle_motion ramp with an -angular_velocity needs -ts_type sphverlet"),
        (pd + ["-sph_force_interval", "-2"], "-sph_force_interval -2 must be >= 0"),
        (gt + ["-gate_motion", "free"], "-gate_motion free needs -gate_mass or -gate_body_density"),
        (gt + ["-gate_motion", "free", "-gate_mass", "-3"], "-gate_mass -3. must be > 0"),
        (gt + ["-gate_motion", "free", "-gate_mass", "3"], "-gate_motion free needs -gate_inertia, or -gate_body_density"),
        (gt + ["-gate_motion", "free", "-gate_mass", "3", "-gate_inertia", "-1"], "-gate_inertia -1. must be > 0"),
        (gt + ["-gate_motion", "free", "-gate_mass", "3", "-gate_inertia", "1,2"], "-gate_inertia 1,2 has more than the 1 values it takes"),
        (gt + ["-gate_motion", "free", "-gate_body_density", "500", "-gate_constrain", "x,spin"], "-gate_constrain spin is not one of x, y, rotation"),
        (gt + ["-gate_motion", "free", "-gate_body_density", "500", "-gate_load", "1,2,3"], "-gate_load 1,2,3 has more than the 2 values it takes"),
        (case("dambreak3d.yaml") + ["-sph_dp", "0.0146", "-sph_max_steps", "3", "-tank_angular_velocity", "1", "-tank_rotation_axis", "0,0,0"] + out, "-tank_rotation_axis (0., 0., 0.) is not a direction"),
        (ic + ["-floor_friction_angle", "90"], "-floor_friction_angle 90. is outside [0, 90) (degrees)"),
        (ic + ["-floor_friction_angle", "-5"], "-floor_friction_angle -5. is outside [0, 90) (degrees)"),
        (ic + ["-floor_friction_angle", "nan"], "-floor_friction_angle"),
        (ic + ["-floor_adhesion", "-1"], "-floor_adhesion -1. must be finite and >= 0 (Pa)"),
        (ic + ["-floor_adhesion", "inf"], "-floor_adhesion"),
        (case("passive_wall2d.yaml") + ["-sph_dp", "0.05", "-sph_max_steps", "3", "-wall_adhesion", "100"] + out, "-wall_adhesion needs -wall_friction_angle"),
        (ic + ["-sph_friction_slip_length", "0"], "-sph_friction_slip_length 0. is outside (0, 1000]"),
        (ic + ["-sph_friction_rest_time", "-1"], "-sph_friction_rest_time -1. is outside (0, 1e6]"),
    ]:
        add(args, want)

    # -- case files ---------------------------------------------------------------------------------
    with open(os.path.join(A.examples, "dambreak2d.yaml")) as fp:
        dam = fp.read()

    def yaml(name, text):
        p = path(name)
        with open(p, "w") as fp:
            fp.write(text)
        return p

    def ycase(name, text, want):
        add(["-options_file_yaml", yaml(name, text), "-sph_dp", "0.0146", "-sph_max_steps", "3"] + out, want)

    ycase("empty.yaml", "", "empty.yaml: the file holds no options")
    ycase("comments.yaml", "# a case file with only comments\n\n   \n", "comments.yaml: the file holds no options")
    ycase("syntax.yaml", "sph:\n  dim: 2\n  bodies: [water\n   end_time: : 1\n", "syntax.yaml: not a valid YAML options file")
    ycase("tabs.yaml", "sph:\n\tdim: 2\n", "tabs.yaml")
    ycase("end_tme.yaml", dam.replace("  end_time: 0.4", "  end_tme: 0.4"), "missing required option -sph_end_time (s); the unknown option -sph_end_tme 0.4 may be meant")
    ycase("av_alpah.yaml", dam.replace("  av_alpha: 0.1", "  av_alpah: 0.1"), "-sph_av_alpah 0.1 (did you mean -sph_av_alpha?)")
    ycase("unlisted_body.yaml", dam + "wter:\n  density: 1000\n", "-wter_density 1000")
    ycase("no_value.yaml", dam.replace("  cfl: 0.5", "  cfl:"), "-sph_cfl needs a value")
    ycase("twice.yaml", dam.replace("bodies: water,tank", "bodies: water,tank,water"), "lists the body water twice")
    ycase("top_key.yaml", dam + "sp:\n  dim: 2\n", "-sp_dim 2")
    ycase("missing_density.yaml", dam.replace("  density: 1000\n  sound_speed", "  sound_speed"), "-water_density")
    ycase("no_bodies.yaml", dam.replace("  bodies: water,tank\n", ""), "missing required option -sph_bodies")
    ycase("string_dim.yaml", dam.replace("  dim: 2", "  dim: two"), "-sph_dim two is not an integer")
    with open(path("binary.yaml"), "wb") as fp:
        fp.write(b"\x00\xff\xfe garbage \x01\x02" * 50)
    add(["-options_file_yaml", path("binary.yaml")] + out, "binary.yaml")
    add(["-options_file_yaml", os.path.join(W, "no_such_case.yaml")] + out, "no_such_case.yaml: cannot read the file")
    add(["-options_file_yaml", path("")] + out, "-options_file_yaml " + path(""))
    add(out + ["-options_file_yaml"], "-options_file_yaml needs a file name")
    add(["-options_file_yaml", ""] + out, "-options_file_yaml: empty file name")

    # -- restart files ------------------------------------------------------------------------------
    chk = ck["fluid"]
    size = os.path.getsize(chk)
    rs = c + ["-sph_max_steps", "10"]

    def damaged(name, edit):
        p = path(name)
        shutil.copyfile(chk, p)
        with open(p, "r+b") as fp:
            data = bytearray(fp.read())
            data = edit(data)
            fp.seek(0)
            fp.truncate()
            fp.write(data)
        return p

    def flip(off, bit=0):
        def e(b):
            b[off + bit // 8] ^= 1 << (bit % 8)
            return b
        return e

    add(rs + ["-sph_restart", os.path.join(W, "no_such_checkpoint.h5")], "no_such_checkpoint.h5: cannot open the checkpoint")
    add(rs + ["-sph_restart", yaml("empty.h5", "")], "empty.h5: not a GSPH checkpoint (not an HDF5 file)")
    add(rs + ["-sph_restart", yaml("text.h5", "checkpoint\n" * 100)], "text.h5: not a GSPH checkpoint")
    add(rs + ["-sph_restart", path("")], "-sph_restart " + path(""))
    for k, cut in enumerate([100, size // 2, size - 33, size - 32, size - 1]):
        add(rs + ["-sph_restart", damaged("truncated_%d.h5" % k, lambda b, cut=cut: b[:cut])], "truncated_%d.h5" % k)
    soff, ssz = chunk_offset(chk, "/particles/state")
    ioff, isz = chunk_offset(chk, "/particles/id")
    for k, (off, bit) in enumerate([(0, 1), (9, 3), (soff + 8 * 7, 0), (soff + ssz // 2, 52), (ioff + 16, 61), (soff - 40, 2), (size - 20, 0), (size - 3, 5), (size - 30, 1)]):
        add(rs + ["-sph_restart", damaged("flipped_%d.h5" % k, flip(off, bit))], "flipped_%d.h5" % k)
    add(rs + ["-sph_restart", damaged("flipped_2ranks.h5", flip(soff + ssz // 3, 40))], "flipped_2ranks.h5", 2)
    add(rs + ["-sph_restart", damaged("zeroed.h5", lambda b: b[:soff] + bytes(ssz) + b[soff + ssz:])], "zeroed.h5: the checkpoint does not match its checksum")
    add(rs + ["-sph_restart", chk, "-sph_dp", "0.0073"], "body water has the spacing 0.0146 m in the checkpoint, 0.0073 m in this case")
    add(rs + ["-sph_restart", chk, "-sph_h_factor", "1.2"], "has particles of smoothing length")
    add(rs + ["-sph_restart", chk, "-sph_bodies", "water,tank,drop", "-drop_lower", "0.3,0.3", "-drop_upper", "0.35,0.35", "-drop_density", "1000", "-drop_sound_speed", "20"],
        "the checkpoint is of the bodies water,tank, -sph_bodies names water,tank,drop")
    add(rs + ["-sph_restart", chk, "-sph_end_time", "1e-9"], "-sph_end_time 1e-09 s is not after the time of the checkpoint -sph_restart " + chk)
    add(rs + ["-sph_restart", chk, "-sph_max_steps", "1"], "-sph_max_steps 1 is not after the step of the checkpoint -sph_restart " + chk)
    add(rs + ["-sph_restart", ck["3d"]], "the checkpoint is 3D, but -sph_dim is 2")
    add(a + ["-sph_max_steps", "10", "-sph_restart", ck["soil"], "-bars_material", "mohrcoulomb"], "body bars is druckerprager in the checkpoint, mohrcoulomb in this case")
    add(a + ["-sph_max_steps", "10", "-sph_restart", chk], "the checkpoint is of the bodies water,tank, -sph_bodies names bars,box")
    add(rs + ["-sph_restart", sorted(os.path.join(d, "h5", f) for f in os.listdir(os.path.join(d, "h5")))[-1]], "not a GSPH checkpoint (an HDF5 file without the gsph_checkpoint attribute)")

    # damaged checkpoints of the format without a checksum (3): the values themselves are checked
    def format3(name, edit):
        p = path(name)
        shutil.copyfile(chk, p)
        strip_trailer(p)
        with h5py.File(p, "r+") as h:
            h.attrs["gsph_checkpoint"] = np.int32(3)
            del h.attrs["dp"]
            edit(h)
        return p

    def set_state(h, r, c, v):
        """state[r, c] = v, r counted among the fluid (body 0) particles"""
        s = h["/particles/state"][...]
        r = int(np.flatnonzero(np.asarray(h["/particles/body"]).ravel() == 0)[r])
        s[r, c] = v
        h["/particles/state"][...] = s

    def set_ds(name, i, v):
        def e(h):
            s = h[name][...]
            s[i] = v
            h[name][...] = s
        return e

    add(rs + ["-sph_restart", format3("f3_nan.h5", lambda h: set_state(h, 5, 1, np.nan))], "f3_nan.h5: particle id")
    add(rs + ["-sph_restart", format3("f3_density.h5", lambda h: set_state(h, 7, 4, -1.0))], "f3_density.h5: particle id")
    add(rs + ["-sph_restart", format3("f3_speed.h5", lambda h: set_state(h, 9, 2, 1e6))], "f3_speed.h5: particle id")
    add(rs + ["-sph_restart", format3("f3_id.h5", set_ds("/particles/id", 3, 2.5))], "f3_id.h5: a particle id is not an integer")
    add(rs + ["-sph_restart", format3("f3_id_big.h5", set_ds("/particles/id", 3, 1e300))], "f3_id_big.h5: a particle id is not an integer")
    add(rs + ["-sph_restart", format3("f3_body.h5", set_ds("/particles/body", 4, 7))], "f3_body.h5: a particle's body index")
    add(rs + ["-sph_restart", format3("f3_mass.h5", set_ds("/particles/mass", 4, 0.0))], "f3_mass.h5: particle id")
    add(rs + ["-sph_restart", format3("f3_h.h5", set_ds("/particles/h", 4, 0.5))], "f3_h.h5: body")

    def attr(name, value):
        def e(h):
            h.attrs[name] = value
        return e

    add(rs + ["-sph_restart", format3("f3_time.h5", attr("time", np.float64(np.nan)))], "f3_time.h5: the checkpoint's attribute time is out of range")
    add(rs + ["-sph_restart", format3("f3_hmax.h5", attr("hmax", np.float64(-1)))], "f3_hmax.h5: the checkpoint's attribute hmax is out of range")
    add(rs + ["-sph_restart", format3("f3_step.h5", attr("step", np.int32(-4)))], "f3_step.h5: the checkpoint's attribute step is out of range")
    add(rs + ["-sph_restart", format3("f3_count.h5", attr("nparticles", np.int64(-3)))], "f3_count.h5")

    def newer(name):
        p = path(name)
        shutil.copyfile(chk, p)
        strip_trailer(p)
        with h5py.File(p, "r+") as h:
            h.attrs["gsph_checkpoint"] = np.int32(99)
        add_trailer(p)
        return p

    add(rs + ["-sph_restart", newer("f99.h5")], "f99.h5: checkpoint format 99")
    no_trailer = path("no_trailer.h5")
    shutil.copyfile(chk, no_trailer)
    strip_trailer(no_trailer)
    add(rs + ["-sph_restart", no_trailer], "no_trailer.h5: the checkpoint (format 4) has lost its checksum trailer")
    return cases

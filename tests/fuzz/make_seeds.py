#!/usr/bin/python3
"""Regenerate the fuzz seeds (tests/fuzz/seeds/<target>/) from the examples and a gsph binary:

  tests/fuzz/make_seeds.py build/gsph

checkpoint: checkpoints of the two cases of fuzz_checkpoint.cpp (the dam break at dp 14.6 mm, the
            aluminium bars at 10 mm), each in format 4 and as format 3 (no checksum trailer);
case:       every example case file and a few broken ones;
stl:        the pier of examples/dambreak_pier3d.yaml in ASCII and in binary, a unit cube, an open box;
heightmap:  examples/data/ground.txt, a 2 x 2 grid, a grid with a missing height.
The corpus (tests/fuzz/corpus/<target>/) is what libFuzzer kept from runs of the targets (merged)."""
import os, shutil, struct, subprocess, sys, tempfile
import h5py, numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EX = os.path.join(ROOT, "examples")
sys.path.insert(0, os.path.join(ROOT, "tests", "regression"))
import bad_inputs  # noqa: E402  (the trailer helpers)

gsph = sys.argv[1]
seeds = os.path.join(HERE, "seeds")
for t in ("checkpoint", "case", "stl", "heightmap"):
    shutil.rmtree(os.path.join(seeds, t), ignore_errors=True)
    os.makedirs(os.path.join(seeds, t))
work = tempfile.mkdtemp()
for name, case, dp in (("fluid", "dambreak2d.yaml", "0.0146"), ("soil", "aluminium_bars2d.yaml", "0.01")):
    d = os.path.join(work, name)
    subprocess.run([gsph, "-options_file_yaml", os.path.join(EX, case), "-sph_dp", dp, "-sph_max_steps", "2", "-sph_checkpoint_interval", "2",
                    "-sph_output_interval", "0", "-sph_output_dir", d, "-sph_monitor", "0"], check=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    v4 = os.path.join(seeds, "checkpoint", name + "_format4.h5")
    shutil.copyfile(os.path.join(d, "checkpoint_00000002.h5"), v4)
    v3 = os.path.join(seeds, "checkpoint", name + "_format3.h5")
    shutil.copyfile(v4, v3)
    bad_inputs.strip_trailer(v3)
    with h5py.File(v3, "r+") as h:
        h.attrs["gsph_checkpoint"] = np.int32(3)
        del h.attrs["dp"]
for f in sorted(os.listdir(EX)):
    if f.endswith(".yaml"):
        shutil.copyfile(os.path.join(EX, f), os.path.join(seeds, "case", f))
with open(os.path.join(EX, "dambreak2d.yaml")) as fp:
    dam = fp.read()
for name, text in (("typo.yaml", dam.replace("end_time", "end_tme")), ("broken.yaml", "sph:\n  dim: 2\n  bodies: [water\n"), ("empty.yaml", "")):
    with open(os.path.join(seeds, "case", name), "w") as fp:
        fp.write(text)
shutil.copyfile(os.path.join(EX, "data", "pier.stl"), os.path.join(seeds, "stl", "pier_ascii.stl"))
tris = []
with open(os.path.join(EX, "data", "pier.stl")) as fp:
    v = [tuple(map(float, l.split()[1:4])) for l in fp if l.strip().startswith("vertex")]
tris = [v[i:i + 3] for i in range(0, len(v), 3)]
with open(os.path.join(seeds, "stl", "pier_binary.stl"), "wb") as fp:
    fp.write(b"pier, binary".ljust(80, b" ") + struct.pack("<I", len(tris)))
    for t in tris:
        fp.write(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *p) for p in t) + b"\0\0")
cube = [(i & 1, (i >> 1) & 1, (i >> 2) & 1) for i in range(8)]
quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
ct = [(cube[a], cube[b], cube[c]) for a, b, c, d in quads] + [(cube[a], cube[c], cube[d]) for a, b, c, d in quads]
for name, ts in (("cube.stl", ct), ("open_box.stl", ct[:-2])):
    with open(os.path.join(seeds, "stl", name), "w") as fp:
        fp.write("solid c\n" + "".join("facet normal 0 0 0\nouter loop\n" + "".join("vertex %g %g %g\n" % p for p in t) + "endloop\nendfacet\n" for t in ts) + "endsolid c\n")
shutil.copyfile(os.path.join(EX, "data", "ground.txt"), os.path.join(seeds, "heightmap", "ground.txt"))
with open(os.path.join(seeds, "heightmap", "grid2x2.txt"), "w") as fp:
    fp.write("# a 2 x 2 grid\n0 1 2 0 1 2\n1 1\n1 2\n")
with open(os.path.join(seeds, "heightmap", "missing.txt"), "w") as fp:
    fp.write("0 0.5 3 0 0.5 2\n1 1 1\n1 1\n")
shutil.rmtree(work)
print("seeds in", seeds)

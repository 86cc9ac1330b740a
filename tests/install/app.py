"""The installed Python module (cmake --install puts it under <prefix>/lib/python3.X/dist-packages):
the embedding application's tiny dam break from Python, against the installed libgsph."""
import os
import sys

import gsph

prefix = os.path.realpath(sys.argv[1])
assert os.path.realpath(gsph.__file__).startswith(prefix), gsph.__file__
with open("/proc/self/maps") as fp:
    libs = {l.split()[-1] for l in fp if "libgsph.so" in l}
assert libs and all(os.path.realpath(l).startswith(prefix) for l in libs), libs
s = gsph.Solver(options={"sph_dim": 2, "sph_domain_lower": [-0.05, -0.05], "sph_domain_upper": [0.64, 0.7], "sph_gravity": [0, -9.81],
                         "sph_dp": 0.0146, "sph_end_time": 1, "sph_max_steps": 20, "sph_bodies": "water,tank",
                         "water_lower": [0, 0], "water_upper": [0.146, 0.292], "water_density": 1000, "water_sound_speed": 20,
                         "tank_type": "wall", "tank_shape": "tank", "tank_lower": [0, 0], "tank_upper": [0.584, 0.6], "tank_density": 1000,
                         "sph_output_interval": 0})
s.setup()
m0 = s.diagnostics()["mass"]
s.solve()
d = s.diagnostics()
assert d["step"] == 20 and abs(d["mass"] - m0) <= 1e-12 * m0
print("embedded GSPH from Python %s: %d particles, %d steps, t = %g s" % (gsph.version, d["particles"], d["step"], d["time"]))

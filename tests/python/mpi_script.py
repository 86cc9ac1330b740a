"""Run under mpiexec -n 2 /usr/bin/python3 mpi_script.py CASE OUTDIR: the dam break on an mpi4py
communicator, with a check that every rank sees its own particles and the same error."""
import json
import sys

from mpi4py import MPI  # MPI first, as an mpi4py application does; PETSc then uses it

import gsph

case, out = sys.argv[1], sys.argv[2]
comm = MPI.COMM_WORLD
opts = {"sph_dp": 0.0146, "sph_end_time": 0.1, "sph_output_interval": 0.05, "sph_output_format": "hdf5", "sph_monitor": 0,
        "sph_output_dir": out, "sph_summary": out + "/summary.json"}
s = gsph.Solver(case, options=opts, comm=comm)
steps = []
s.solve(monitor=lambda solver, step, t: steps.append(step))
ids = s.field("id")[:, 0]
n = comm.allreduce(len(ids))
allids = sorted(i for part in comm.allgather(ids.tolist()) for i in part)
try:
    gsph.Solver(case, options={"sph_end_time": -1}, comm=comm)
    err = None
except gsph.Error as e:
    err = str(e)
report = {"rank": comm.rank, "size": comm.size, "ts_size": s.ts.comm.size, "n_local": s.n_local, "n_global": s.n_global,
          "n_sum": n, "unique_ids": len(set(allids)) == len(allids), "steps": len(steps), "error": err}
reports = comm.gather(report)
if comm.rank == 0:
    with open(out + "/ranks.json", "w") as fp:
        json.dump(reports, fp)

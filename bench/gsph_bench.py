#!/usr/bin/python3
"""GSPH benchmarks: throughput, pair interactions, memory and parallel efficiency. Prints figures,
never fails on time.

  bench/gsph_bench.py [--gsph build/gsph] [--quick] [--max-ranks 2] [--max-threads 2] [--sphinxsys-case] [--fos]
  bench/gsph_bench.py --neighbours [--baseline OTHER_GSPH [--runs 3]]

Cases (examples/ with overrides): the 2D dam break at ~1e5 particles and the 3D dam break at
~2e5, the 2D aluminium-bar collapse at ~1e5 and the 3D soil collapse at ~2e5, a fixed number of
steps, no output; at 1 and 2 threads and 1 and 2 ranks. Then the 2D dam
break from 1e4 to 1e6 particles on one core, to show that the throughput stays flat (Morton
order keeps the neighbour data local). Figures per run:
  particle-steps/s   N * steps / wall time of the step loop
  pairs/s            pair interactions inside the kernel support per second (each ordered pair
                     i <- j counted once per step with the default velocity Verlet, whose kick
                     and drift loops together make one interaction; once per stage with RK)
  bytes/particle     peak resident memory (all ranks) / N
  --memory           also the bytes per particle of each array (the summary's performance.memory)

--dualsphysics-case: DualSPHysics's own 2D dam break (examples/dambreak_dualsphysics2d.yaml) to 0.4 s,
1 thread and --max-threads, wall time and ms/step against DualSPHysics 5.4's figures.

--blade: the cutting blade of examples/blade2d.yaml (dp = 6.25 mm, 400 steps) moving at 0.1 m/s and
at rest, 1 and 2 threads and ranks, with the rebuilds of the neighbour lists per step.

--neighbours: the neighbour search alone, on the three blocks of bench/cases/refined_blocks{2,3}d.yaml
(spacing dp, dp/2, dp/4: two levels of refinement) and on the same blocks with one spacing, each
with one cell grid of the largest h (-sph_neighbour_classes false, the search before classes) and
with one grid per class of h; one thread, one list build each (the blocks are at rest). Figures:
  candidates/pair    particles in the scanned cells per listed pair inside the support r < kappa h_ij
  listed/pair        list entries (support + skin) per pair inside the support
  build              the SPHNeighbours event (-log_view) per build
With --baseline, also the 2D dam break to t = 0.1 s, --runs (3) runs of each binary interleaved, medians of
the SPHNeighbours event and of the wall time (the uniform path must not get slower).
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(gsph, case, args, ranks, threads, work):
    summ = os.path.join(work, "s.json")
    cmd = [gsph, "-options_file_yaml", os.path.join(ROOT, "examples", case), "-sph_output_interval", "0",
           "-sph_monitor", "0", "-sph_end_time", "100", "-sph_summary", summ, "-sph_output_dir", work] + args
    if ranks > 1:
        cmd = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(ranks)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_PROC_BIND="false")
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode:
        sys.exit("benchmark run failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
    with open(summ) as fp:
        return json.load(fp)


def line(name, s, base=None, cores=1):
    perf = s["performance"]
    eff = ""
    if base is not None:
        eff = "  efficiency %5.1f%%" % (100.0 * perf["particle_steps_per_second"] / (cores * base))
    once = 100.0 * perf.get("pair_interactions_once", 0) / max(1, perf["pair_interactions"])
    print("%-34s N %8d  steps %4d  %9.3e particle-steps/s  %9.3e pairs/s (%3.0f%% once)  %6.0f B/particle%s" % (
        name, s["particles"], s["steps"], perf["particle_steps_per_second"], perf["pair_interactions_per_second"], once,
        perf["memory_per_particle_bytes"], eff))
    sys.stdout.flush()
    return perf["particle_steps_per_second"]


def memory_table(s):
    """Where the bytes go (the summary's performance.memory): bytes per particle of each array."""
    mem, n = s["performance"].get("memory", {}), s["particles"]
    print("    %-22s %9s" % ("memory, per particle", "B"))
    for k, v in mem.items():
        print("    %-22s %9.1f" % (k, v / n))
    print("    %-22s %9.1f" % ("peak RSS", s["performance"]["peak_rss_bytes"] / n))


def threads_ranks(a, work, case, cases, steps, rebuilds=False):
    """Each (name, args) of cases for steps steps on 1 rank x 1 thread, 1 x 2 and 2 x 1, with the
    efficiency against the first (and the rebuilds of the neighbour lists per step)."""
    for name, args in cases:
        args = args + ["-sph_max_steps", steps]
        s1 = run(a.gsph, case, args, 1, 1, work)
        base = line("%s, 1 rank x 1 thread" % name, s1)
        if rebuilds:
            print("%34s rebuilds %d in %d steps (%.3f per step)" % ("", s1["performance"]["rebuilds"], s1["steps"], s1["performance"]["rebuilds"] / max(1, s1["steps"])))
        if a.max_threads >= 2:
            line("%s, 1 rank x 2 threads" % name, run(a.gsph, case, args, 1, 2, work), base, 2)
        if a.max_ranks >= 2:
            line("%s, 2 ranks x 1 thread" % name, run(a.gsph, case, args, 2, 1, work), base, 2)


def neighbour_run(gsph, case, args, work, info=True):
    """One run with -log_view and (info) -info on the solver's class: the particle count, the first
    build's statistics (classes, candidates, listed, inside the support; None without info), the
    SPHNeighbours event (count, seconds) and the wall time."""
    summ = os.path.join(work, "n.json")
    cmd = [gsph, "-options_file_yaml", case, "-sph_output_interval", "0", "-sph_monitor", "0", "-sph_output_dir", work,
           "-sph_summary", summ, "-log_view"] + (["-info", ":sph"] if info else []) + args
    t0 = time.time()
    p = subprocess.run(cmd, env=dict(os.environ, OMP_NUM_THREADS="1", OMP_PROC_BIND="false"), capture_output=True, text=True)
    wall = time.time() - t0
    if p.returncode:
        sys.exit("benchmark run failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
    stats, event = None, None
    for ln in p.stdout.splitlines():
        m = re.search(r"neighbour lists: (\d+) class(?:es)? of h, (\d+) candidates, (\d+) listed, (\d+) inside the support", ln)
        if m and stats is None:
            stats = [int(g) for g in m.groups()]
        if ln.startswith("SPHNeighbours "):
            f = ln.split()
            event = (int(f[1]), float(f[3]))
    with open(summ) as fp:
        n = json.load(fp)["particles"]
    return n, stats, event, wall


def neighbours(a, work):
    print("Neighbour search, 1 thread, one build of the lists (blocks at rest); before = one grid of the largest h")
    for dim in (2, 3):
        case = os.path.join(HERE, "cases", "refined_blocks%dd.yaml" % dim)
        dp = 0.01 if dim == 2 else 0.02
        for label, args in (("one h (dp/2)", ["-coarse_dp", repr(dp / 2), "-medium_dp", repr(dp / 2), "-fine_dp", repr(dp / 2)]),
                            ("dp, dp/2, dp/4", [])):
            for mode in ("false", "true"):
                n, (nc, cand, listed, inside), ev, _ = neighbour_run(a.gsph, case, args + ["-sph_max_steps", "1", "-sph_neighbour_classes", mode], work)
                print("%dD %-15s %-6s N %6d  classes %d  candidates/pair %7.2f  listed/pair %5.2f  build %8.1f ms" % (
                    dim, label, "before" if mode == "false" else "after", n, nc, cand / inside, listed / inside, 1e3 * ev[1] / ev[0]))
                sys.stdout.flush()
    if a.baseline:
        print("2D dam break to t = 0.1 s (uniform h), 1 thread, %d interleaved runs each, medians:" % a.runs)
        res = {}
        for _ in range(a.runs):
            for name, exe in (("baseline", a.baseline), ("this", a.gsph)):
                _, _, ev, wall = neighbour_run(exe, os.path.join(ROOT, "examples", "dambreak2d.yaml"), ["-sph_end_time", "0.1"], work, info=False)
                res.setdefault(name, []).append((ev[1], wall, ev[0]))
        for name, v in res.items():
            print("  %-8s SPHNeighbours %.3f s (%d builds)  wall %.2f s" % (name, statistics.median(x[0] for x in v), v[0][2], statistics.median(x[1] for x in v)))
        b, t = res["baseline"], res["this"]
        print("  ratio this/baseline: SPHNeighbours %.3f, wall %.3f" % (statistics.median(x[0] for x in t) / statistics.median(x[0] for x in b),
                                                                    statistics.median(x[1] for x in t) / statistics.median(x[1] for x in b)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gsph", default=os.path.join(ROOT, "build", "gsph"))
    ap.add_argument("--quick", action="store_true", help="smaller cases, fewer steps")
    ap.add_argument("--max-ranks", type=int, default=2)
    ap.add_argument("--max-threads", type=int, default=2)
    ap.add_argument("--sphinxsys-case", action="store_true", help="also time the bar collapse run quoted for SPHinXsys (minutes)")
    ap.add_argument("--dualsphysics-case", action="store_true", help="also time DualSPHysics's own 2D dam break (examples/dambreak_dualsphysics2d.yaml, 24k particles, to 0.4 s) on 1 thread and on --max-threads, against DualSPHysics 5.4's figures on this machine kind (minutes)")
    ap.add_argument("--only", action="store_true", help="with --refine, --blade, --fos, --sphinxsys-case or --dualsphysics-case: only those, not the four standard cases and the size sweep")
    ap.add_argument("--refine", action="store_true", help="also a refined case (the 2D aluminium collapse with the right half of the block split at the start) beside the uniform coarse and fine ones, 1 and 2 threads and ranks")
    ap.add_argument("--blade", action="store_true", help="also the cutting blade (examples/blade2d.yaml) moving and at rest, 1 and 2 threads and ranks")
    ap.add_argument("--fos", action="store_true", help="also time a factor of safety: the 2D ACADS slope at H/20, bisection to 1%%, 1 and 2 threads (minutes)")
    ap.add_argument("--memory", action="store_true", help="with the standard cases: where each byte goes (the arrays, the swarm's fields, the rate Vecs, the rest of peak RSS) per particle, from the 1-rank 1-thread run")
    ap.add_argument("--neighbours", action="store_true", help="only the neighbour search: candidates per pair and build time, one h and refined blocks, 2D and 3D")
    ap.add_argument("--baseline", help="with --neighbours: another gsph binary to time the uniform 2D dam break against")
    ap.add_argument("--runs", type=int, default=3, help="with --baseline: runs of each binary")
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="gsph_bench_")
    if a.neighbours:
        neighbours(a, work)
        return
    q = a.quick
    cases = [
        ("2D dam break", "dambreak2d.yaml", ["-sph_dp", "0.0014" if q else "0.00068", "-sph_max_steps", "40" if q else "100"]),
        ("3D dam break", "dambreak3d.yaml", ["-sph_dp", "0.0073" if q else "0.0045", "-sph_max_steps", "10" if q else "30"]),
        ("2D aluminium collapse", "aluminium_bars2d.yaml", ["-sph_dp", "0.001" if q else "0.00045", "-sph_max_steps", "40" if q else "100"]),
        ("3D soil collapse", "soil_collapse3d.yaml", ["-sph_dp", "0.006" if q else "0.0041", "-sph_max_steps", "10" if q else "30"]),
    ]
    print("GSPH benchmark (%s); timings are noisy on shared machines: compare ratios within one run" % (os.uname().nodename))
    pairs1 = {}
    if a.only:
        cases = []
    for name, case, args in cases:
        s1 = run(a.gsph, case, args, 1, 1, work)
        base = line("%s, 1 rank x 1 thread" % name, s1)
        if a.memory:
            memory_table(s1)
        pairs1[name] = s1["performance"]["pair_interactions_per_second"]
        t = 2
        while t <= a.max_threads:
            line("%s, 1 rank x %d threads" % (name, t), run(a.gsph, case, args, 1, t, work), base, t)
            t *= 2
        r = 2
        while r <= a.max_ranks:
            line("%s, %d ranks x 1 thread" % (name, r), run(a.gsph, case, args, r, 1, work), base, r)
            r *= 2
    for d in ("2D", "3D") if cases else ():
        fl, so = pairs1["%s dam break" % d], pairs1["2D aluminium collapse" if d == "2D" else "3D soil collapse"]
        print("%s: cost per pair of the soil rates relative to the fluid rates: %.2f" % (d, fl / so))
    if a.sphinxsys_case:
        # the run SPHinXsys takes 237 s for on this machine kind: bar collapse at dp = 2 mm, h = 1.3 dp, to 0.8 s
        s = run(a.gsph, "bar_collapse_sphinxsys2d.yaml", ["-sph_end_time", "0.8"], 1, a.max_threads, work)
        line("bar collapse (E 5.84 MPa, phi 21.9), %d threads" % a.max_threads, s)
        print("  wall time %.1f s for t = 0.8 s" % s["performance"]["wall_time"])
    if a.dualsphysics_case:
        # DualSPHysics 5.4 CPU on this machine kind (issue 15): 119.6 s with 2 threads, 12,687 steps,
        # 9.4 ms/step; 215.6 s on 1 thread
        for t in sorted({1, a.max_threads}):
            s = run(a.gsph, "dambreak_dualsphysics2d.yaml", ["-sph_end_time", "0.4"], 1, t, work)
            line("DualSPHysics dam break, %d thread%s" % (t, "s" if t > 1 else ""), s)
            w = s["performance"]["wall_time"]
            print("  wall time %.1f s for t = 0.4 s, %d steps, %.2f ms/step (DualSPHysics 5.4: %s)" % (w, s["steps"], 1e3 * w / max(1, s["steps"]),
                  "119.6 s, 12,687 steps, 9.4 ms/step on 2 threads" if t > 1 else "215.6 s on 1 thread"))
    if a.refine:
        # dynamic refinement (issue 10): the bars at dp, the same with the block's right half split
        # into dp/2 daughters at the first step (-bars_refine region), and the bars at dp/2
        dp = 0.002 if q else 0.001
        steps = "40" if q else "100"
        rcases = [("bars uniform dp", ["-sph_dp", str(dp)]),
                  ("bars refined half", ["-sph_dp", str(dp), "-bars_refine", "region", "-bars_refine_box", "0.1,-1,1,1"]),
                  ("bars uniform dp/2", ["-sph_dp", str(dp / 2)])]
        print("dynamic refinement: the 2D aluminium collapse, %s steps, dp = %g m (refined: the right half of the block at dp/2)" % (steps, dp))
        threads_ranks(a, work, "aluminium_bars2d.yaml", rcases, steps)
    if a.blade:
        # a moving body (issue 12): the cutting blade of examples/blade2d.yaml against the same case
        # with the blade at rest; the rebuilds per step are the skin's (the blade moves 0.1 m/s)
        dp = 0.0125 if q else 0.00625
        steps = "200" if q else "400"
        bcases = [("blade moving", ["-sph_dp", str(dp), "-blade_motion", "constant", "-blade_motion_ramp_time", "0"]),
                  ("blade at rest", ["-sph_dp", str(dp), "-blade_motion", "constant", "-blade_velocity", "0,0", "-blade_motion_ramp_time", "0"])]
        print("moving body: the 2D cutting blade, %s steps, dp = %g m (moving: 0.1 m/s from the start)" % (steps, dp))
        threads_ranks(a, work, "blade2d.yaml", bcases, steps, rebuilds=True)
    if a.fos:
        # time to a factor of safety (issue 11): examples/acads_slope2d.yaml, 2680 particles, trials of 8 s
        # under kinetic damping, bracket 0.8..1.3 bisected to 1% (8 trials), no output, no final run
        for t in sorted({1, a.max_threads}):
            summ = os.path.join(work, "fos.json")
            cmd = [a.gsph, "-options_file_yaml", os.path.join(ROOT, "examples", "acads_slope2d.yaml"), "-sph_fos", "-sph_fos_bracket", "0.8,1.3",
                   "-sph_fos_tolerance", "0.01", "-sph_fos_final_run", "false", "-sph_output_interval", "0", "-sph_monitor", "0",
                   "-sph_summary", summ, "-sph_output_dir", work]
            t0 = time.time()
            p = subprocess.run(cmd, env=dict(os.environ, OMP_NUM_THREADS=str(t), OMP_PROC_BIND="false"), capture_output=True, text=True)
            wall = time.time() - t0
            if p.returncode:
                sys.exit("benchmark run failed: %s\n%s" % (" ".join(cmd), p.stderr[-2000:]))
            with open(summ) as fp:
                f = json.load(fp)["factor_of_safety"]
            print("factor of safety, 2D ACADS slope (H/20), %d thread%s: F = %.3f in %.1f s (%d trials, %.1f s each)" % (t, "s" if t > 1 else "", f["F"], wall, len(f["trials"]), wall / len(f["trials"])))
    if a.only:
        return
    print("2D dam break, 1 core, size sweep: pair interactions/s should stay flat (particle-steps/s also")
    print("moves with the share of wall particles, which have fewer pairs)")
    sweep = [("0.0014", "100"), ("0.00068", "60")] + ([] if q else [("0.00021", "30")])
    base = None
    for dp, steps in sweep:
        s = run(a.gsph, "dambreak2d.yaml", ["-sph_dp", dp, "-sph_max_steps", steps], 1, 1, work)
        line("  dp %s" % dp, s)
        v = s["performance"]["pair_interactions_per_second"]
        base = base or v
        print("%34s pairs/s relative to the smallest: %+.1f%%" % ("", 100.0 * (v - base) / base))


if __name__ == "__main__":
    main()

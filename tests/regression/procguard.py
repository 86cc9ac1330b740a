"""Runs a test's command with a time limit, and says what a hung run was doing.

A run of the test suites that never ends (a deadlock in GSPH, in MPI's start-up or shutdown, a
daemon that outlives its run and holds the output pipe open) would otherwise wait for CTest's limit
of the whole test (900 s) and print nothing about where it stood. Here every command runs in its own
session with a limit (GSPH_TEST_RUN_TIMEOUT seconds, default 420: the longest single run of the
suites takes under 150 s on the CI machine). At the limit the report names each process of the run
(its own session and every descendant, and whatever holds its output pipes open): state, wait channel of each
thread, run time, command line, and a backtrace of every thread from gdb where gdb is installed.
Then the processes are killed, the report is printed, and the command is run once more: a run that
hangs twice fails the test. A retried hang is listed again on the test's last line, so that it is
seen even when the retry passes.
"""
import os
import shutil
import signal
import subprocess
import sys
import time

TIMEOUT = float(os.environ.get("GSPH_TEST_RUN_TIMEOUT", "420"))
HANGS = []  # one line per hung run, for the test's last line


def _processes():
    """{pid: (ppid, sid, state, comm)} of every process readable in /proc."""
    procs = {}
    for e in os.listdir("/proc"):
        if not e.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % e) as fp:
                s = fp.read()
        except OSError:
            continue
        comm = s[s.index("(") + 1:s.rindex(")")]
        f = s[s.rindex(")") + 2:].split()
        procs[int(e)] = (int(f[1]), int(f[3]), f[0], comm)
    return procs


def _holders(pipes):
    """Processes with one of the pipes (inode numbers) open: a daemon left by an ended run keeps them."""
    links = {"pipe:[%d]" % i for i in pipes}
    found = set()
    for e in os.listdir("/proc"):
        if not e.isdigit() or int(e) == os.getpid():
            continue
        try:
            fds = os.listdir("/proc/%s/fd" % e)
        except OSError:
            continue
        for fd in fds:
            try:
                if os.readlink("/proc/%s/fd/%s" % (e, fd)) in links:
                    found.add(int(e))
                    break
            except OSError:
                pass
    return found


def _tree(root, pipes=()):
    """root, the members of its session, the holders of its output pipes and all their descendants
    (a daemon in a session of its own too)."""
    procs = _processes()
    keep = {p for p, (_, sid, _, _) in procs.items() if sid == root} | ({root} if root in procs else set()) | _holders(pipes)
    grew = True
    while grew:
        more = {p for p, (pp, _, _, _) in procs.items() if pp in keep and p not in keep}
        keep |= more
        grew = bool(more)
    return sorted(keep), procs


def _read(path):
    try:
        with open(path) as fp:
            return fp.read().replace("\0", " ").strip()
    except OSError:
        return "?"


def describe(root, pipes=()):
    """A report of the processes of a run: one block per process."""
    pids, procs = _tree(root, pipes)
    gdb = shutil.which("gdb")
    out = []
    for pid in pids:
        ppid, sid, state, comm = procs[pid]
        out.append("  pid %d (%s) ppid %d session %d state %s: %s" % (pid, comm, ppid, sid, state, _read("/proc/%d/cmdline" % pid)[:300]))
        try:
            tasks = sorted(os.listdir("/proc/%d/task" % pid), key=int)
        except OSError:
            tasks = []
        waits = ["%s:%s" % (t, _read("/proc/%d/task/%s/wchan" % (pid, t))) for t in tasks]
        out.append("    threads (tid:kernel wait channel): " + " ".join(waits))
        if gdb and state != "Z" and len(pids) <= 8:
            try:
                g = subprocess.run([gdb, "-p", str(pid), "-batch", "-nx", "-ex", "thread apply all bt 25"],
                                   capture_output=True, text=True, timeout=90)
                bt = [l for l in g.stdout.splitlines() if l.startswith("#") or l.startswith("Thread")]
                out.extend("    " + l[:200] for l in bt[:120])
            except (subprocess.TimeoutExpired, OSError) as e:
                out.append("    gdb: %s" % e)
    return "\n".join(out) if out else "  (no process left)"


def kill(root, pipes=()):
    """SIGKILL to the run's session, the holders of its pipes and every descendant."""
    for _ in range(3):
        pids, _ = _tree(root, pipes)
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        if not pids:
            break
        time.sleep(0.2)


def wait(p, cmd, timeout=None):
    """p.wait() with the limit; True if it ended, False (after the report and the kill) if it hung."""
    try:
        p.wait(timeout=timeout or TIMEOUT)
        return True
    except subprocess.TimeoutExpired:
        report = describe(p.pid)
        kill(p.pid)
        p.wait()
        _hung(cmd, timeout or TIMEOUT, report)
        return False


def _hung(cmd, timeout, report):
    line = "HANG: still running after %.0f s: %s" % (timeout, " ".join(str(c) for c in cmd)[:400])
    HANGS.append(line)
    print(line + "\n" + report, flush=True)
    print(line, file=sys.stderr, flush=True)


def run(cmd, timeout=None, retries=1, **kw):
    """subprocess.run(cmd, capture_output=True, text=True, **kw) in a new session, with the limit;
    a hung run is reported, killed and run again (retries times); FAIL if it hangs every time."""
    timeout = timeout or TIMEOUT
    for attempt in range(retries + 1):
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True, **kw)
        try:
            out, err = p.communicate(timeout=timeout)
            return subprocess.CompletedProcess(cmd, p.returncode, out, err)
        except subprocess.TimeoutExpired:
            pipes = [os.fstat(f.fileno()).st_ino for f in (p.stdout, p.stderr)]
            report = describe(p.pid, pipes)
            kill(p.pid, pipes)
            try:
                p.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                pass
            _hung(cmd, timeout, report)
    raise RuntimeError("hung %d times (over %.0f s each): %s" % (retries + 1, timeout, " ".join(str(c) for c in cmd)))


def summary():
    """'' or the hung runs that were retried, for the test's last line."""
    return "" if not HANGS else " (%d hung run(s) retried: %s)" % (len(HANGS), "; ".join(HANGS))

#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Worker processes of `kcsteer explore --jobs` and `kcsteer optimise --jobs`: they die with
# their parent (kill -9 included), explore streams its rows without temporary files, the
# output is the same bytes for any --jobs, sample counts are range-checked, and the text
# summary never prints nan or inf.
# usage: workers_test.py KCSTEER SOURCE_ROOT      (TAP output)
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import threading
import time
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])

# Generous hang guard, not a speed limit: a worker that outlives its parent by this long
# is an orphan on any machine.
ORPHAN_GUARD_S = 60


def kcs_command(*args):
    return shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, *args]


def run(*args, env=None):
    p = subprocess.run(kcs_command(*args), cwd=ROOT, capture_output=True, text=True, timeout=300, env=env)
    return p.returncode, p.stdout, p.stderr


def proc_stat(pid):
    """(state, ppid, starttime) of a process, or None when it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            s = f.read()
    except OSError:
        return None
    fields = s[s.rindex(")") + 2:].split()
    return fields[0], int(fields[1]), int(fields[19])


def children(pid):
    """{pid: starttime} of the live children of @p pid."""
    out = {}
    for name in os.listdir("/proc"):
        if name.isdigit():
            st = proc_stat(int(name))
            if st and st[1] == pid and st[0] != "Z":
                out[int(name)] = st[2]
    return out


def alive(pid, start):
    st = proc_stat(pid)
    return st is not None and st[0] != "Z" and st[2] == start


def wait_for(p, pattern):
    """Read @p p's stderr progress until a line matches (the run is under way)."""
    seen = ""
    while True:
        line = p.stderr.readline()  # text mode: '\r' ends a line too
        seen += line
        if not line or re.search(pattern, line):
            return seen


def kill9_parent(name, args, pattern, want_workers=2, stop_workers=False):
    """Start a run with workers, kill -9 the parent mid-run, and poll /proc until no worker
    survives (at most ORPHAN_GUARD_S). Any survivor (ours) is killed afterwards.
    @p stop_workers: SIGSTOP the workers first, as a worker deep in a long computation that
    writes nothing would be: it must die with its parent all the same, not at its next
    write to the parent's closed pipe."""
    p = subprocess.Popen([KCS, *args], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen = wait_for(p, pattern)
    kids = {}
    deadline = time.monotonic() + ORPHAN_GUARD_S
    while len(kids) < want_workers and time.monotonic() < deadline and p.poll() is None:
        kids = children(p.pid)
        time.sleep(0.05)
    check(f"{name}: {want_workers} workers running", len(kids) == want_workers, (kids, seen[-300:]))
    if stop_workers:
        for w in kids:
            os.kill(w, signal.SIGSTOP)
    p.kill()
    p.wait()
    p.stderr.close()  # the workers hold the pipe's other end: do not read it
    deadline = time.monotonic() + ORPHAN_GUARD_S
    left = dict(kids)
    while left and time.monotonic() < deadline:
        left = {w: s for w, s in left.items() if alive(w, s)}
        time.sleep(0.05)
    check(f"{name}: no worker outlives a kill -9 of its parent", kids and not left, left)
    for w, s in left.items():
        if alive(w, s):
            os.kill(w, signal.SIGKILL)


def test_orphans(d):
    kill9_parent("explore --jobs 2",
                 ["explore", "specs/sedan-targets.yaml", "--samples", "100000000", "--jobs", "2",
                  "-o", os.path.join(d, "orphan.csv"), "--progress"],
                 r"explore: [1-9][0-9]*/")
    # 200 starts, all solved: the workers are still busy when they are stopped (8 take
    # about 0.4 s; by default only 8 + 200/100 of the screened starts would be solved).
    kill9_parent("optimise --starts 200 --jobs 2 (workers stopped)",
                 ["optimise", "specs/sedan-targets.yaml", "--starts", "200", "--solve", "200",
                  "--jobs", "2", "--progress"],
                 r"optimise: start [1-9][0-9]*/200 finished", stop_workers=True)
    kill9_parent("explore --jobs 2 (workers stopped)",
                 ["explore", "specs/sedan-targets.yaml", "--samples", "100000000", "--jobs", "2",
                  "-o", os.path.join(d, "orphan2.csv"), "--progress"],
                 r"explore: [1-9][0-9]*/", stop_workers=True)


def test_samples_range(d):
    want = ("kcsteer explore: --samples is at most 2^53 = 9007199254740992 (sample indices must stay "
            "exact as JSON numbers), not {}\nTry 'kcsteer explore --help'.\n")
    for n in ("18446744073709551615", "9007199254740993"):
        rc, out, err = run("explore", "specs/sedan-tolerance.yaml", "--samples", n)
        check(f"--samples {n}: exit 2, exact message", rc == 2 and err == want.format(n) and out == "", (rc, err))
    rc, out, err = run("explore", "specs/sedan-tolerance.yaml", "--seed", "18446744073709551615")
    check("--seed 2^64-1: exit 2, exact message (the summary printed it as -1)", rc == 2 and err ==
          "kcsteer explore: --seed is at most 2^53 = 9007199254740992 (it must stay exact as a JSON number), "
          "not 18446744073709551615\nTry 'kcsteer explore --help'.\n", (rc, err))
    # 2^53 itself is accepted: the run gets as far as opening its output (exit 4 here),
    # which it does before evaluating any sample.
    rc, _, err = run("explore", "specs/sedan-tolerance.yaml", "--samples", "9007199254740992",
                     "-o", os.path.join(d, "no-such-dir", "x.csv"))
    check("--samples 2^53 is accepted (the output is opened first: exit 4)", rc == 4 and "cannot write" in err,
          (rc, err))


def test_no_nan(d):
    # Every sample of an oversteering car has no characteristic speed: no finite value.
    spec = os.path.join(d, "oversteer.yaml")
    with open(spec, "w") as f:
        f.write(f"name: oversteer\ndesign: {ROOT}/designs/arbitrary-oversteer.yaml\nobjective: least_change\n"
                "free:\n  vehicle.cg_to_front_axle: {min: 1.3 m, max: 1.4 m}\n"
                "targets:\n  - {metric: characteristic_speed_mps, min: 20 m/s, max: 30 m/s}\n")
    rc, out, err = run("explore", spec, "--samples", "50", "--jobs", "2")
    rows = out.splitlines()[1:]
    check("explore, no finite metric value: rows have an empty cell", rc == 0 and len(rows) == 50
          and all(r.split(",")[2] == "" for r in rows), (rc, err))
    line = [l for l in err.splitlines() if l.startswith("characteristic_speed_mps")]
    check("explore summary: 'none' for statistics that do not exist, never nan or inf",
          line and line[0].split()[1:] == ["0", "g,", "100", "km/h"] + ["none"] * 6 + ["0.0000"] and not re.search(r"nan|inf", err), err)


def open_file_bytes(pids, skip):
    """Bytes in the regular files the processes @p pids hold open, but those under @p skip."""
    total = 0
    for pid in pids:
        try:
            fds = os.listdir(f"/proc/{pid}/fd")
        except OSError:
            continue
        for fd in fds:
            try:
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
                st = os.stat(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if target.startswith(skip) or not (st.st_mode & 0o170000 == 0o100000):
                continue
            total += st.st_size
    return total


def test_temporary_bytes(d):
    """Temporary disk use is bounded: while 400 000 samples stream, kcsteer and its workers
    hold no growing temporary file (the old design kept ~165 B per sample in /tmp)."""
    outdir = os.path.join(d, "out")
    tmp = os.path.join(d, "tmp")
    os.mkdir(outdir)
    os.mkdir(tmp)
    out = os.path.join(outdir, "mc.csv")
    env = dict(os.environ, TMPDIR=tmp)
    p = subprocess.Popen([KCS, "explore", "specs/sedan-tolerance.yaml", "--samples", "400000", "--jobs", "2",
                          "-o", out], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    worst, polls = 0, 0
    while p.poll() is None:
        pids = [p.pid, *children(p.pid)]
        if len(pids) == 3:
            polls += 1
            worst = max(worst, open_file_bytes(pids, outdir))
        time.sleep(0.02)
    err = p.stderr.read().decode()
    p.stderr.close()
    rows = open(out).read().count("\n") if os.path.exists(out) else 0
    check("explore 400 000 samples, --jobs 2: exit 0, every row", p.returncode == 0 and rows == 400001, err[-300:])
    check("explore: at most 1 MiB in open temporary files during the run",
          polls > 0 and worst <= 1 << 20, (polls, worst))
    check("explore: nothing left in TMPDIR", os.listdir(tmp) == [], os.listdir(tmp))


def test_same_bytes(d):
    """Rows and summary do not depend on --jobs, nor on -o versus standard output."""
    base = ("explore", "specs/sedan-targets.yaml", "--samples", "2500", "--method", "lhs", "--seed", "3")
    for fmt in ("csv", "json"):
        outs, sums = [], []
        for jobs in ("1", "2", "3"):
            o, s = os.path.join(d, f"r{jobs}.{fmt}"), os.path.join(d, f"s{jobs}.json")
            rc, _, err = run(*base, "--format", fmt, "--jobs", jobs, "-o", o, "--summary", s)
            outs.append(open(o, "rb").read() if rc == 0 else b"")
            sums.append(open(s, "rb").read() if rc == 0 else b"")
        rc, stdout, err = run(*base, "--format", fmt, "--jobs", "2")
        check(f"explore {fmt}: --jobs 1, 2, 3 give the same rows", outs[0] and outs[0] == outs[1] == outs[2])
        check(f"explore {fmt}: --jobs 1, 2, 3 give the same summary", sums[0] and sums[0] == sums[1] == sums[2])
        check(f"explore {fmt}: standard output is the same bytes as -o", rc == 0 and stdout.encode() == outs[0], err)
    first = json.loads(outs[0].decode().splitlines()[0])
    check("explore json: the header line", first == {"explore": {"method": "lhs", "samples": 2500}}, first)


def test_interrupted_stream(d):
    """SIGTERM on a run streaming JSON lines to standard output: the rows are the prefix
    0..K-1 and the last line says partial, with K."""
    p = subprocess.Popen([KCS, "explore", "specs/sedan-targets.yaml", "--samples", "100000000", "--jobs", "2",
                          "--format", "json", "--progress"],
                         cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    chunks = []  # drain stdout meanwhile, or the full pipe stops the run (as it should)
    reader = threading.Thread(target=lambda: chunks.append(p.stdout.read()))
    reader.start()
    wait_for(p, r"explore: [1-9][0-9]*/")
    p.send_signal(signal.SIGTERM)
    err = p.stderr.read()
    p.wait(timeout=120)
    reader.join(timeout=120)
    out = "".join(chunks)
    lines = out.splitlines()
    check("explore SIGTERM, JSON on stdout: exit 130", p.returncode == 130, err[-300:])
    last = json.loads(lines[-1]) if lines else {}
    done = last.get("explore", {}).get("done", -1)
    check("explore SIGTERM: the last line is the partial marker",
          last == {"explore": {"method": "montecarlo", "samples": 100000000, "done": done, "partial": True,
                               "reason": "interrupted"}} and done > 0, lines[-1:])
    idx = [json.loads(l)["sample"] for l in lines[1:-1]]
    check("explore SIGTERM: rows are the prefix 0..K-1", idx == list(range(done)), (done, len(idx)))
    check("explore SIGTERM: says how many samples were written",
          f"kcsteer explore: interrupted: {done} of 100000000 samples written (partial)\n" in err, err[-300:])
    with open(os.path.join(d, "p.json"), "w") as f:
        f.write(out)
    rc, _, err = run("explore", "specs/sedan-targets.yaml", "--samples", "10", "--format", "json",
                     "-o", os.path.join(d, "p.json"))
    check("explore: a previous partial output is recognised by its last line",
          rc == 0 and f"kcsteer explore: {d}/p.json is the partial output of an interrupted run; this run "
          "starts clean (explore does not resume)\n" in err, err)


def test_worker_killed(d):
    """A worker killed mid-run fails the run: exit 3, the worker named, no -o file."""
    out = os.path.join(d, "killed.csv")
    p = subprocess.Popen([KCS, "explore", "specs/sedan-targets.yaml", "--samples", "100000000", "--jobs", "2",
                          "-o", out, "--progress"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    wait_for(p, r"explore: [1-9][0-9]*/")
    kids = children(p.pid)
    w = min(kids) if kids else None
    if w:
        os.kill(w, signal.SIGKILL)
    _, err = p.communicate(timeout=120)
    check("explore, a worker killed: exit 3", p.returncode == 3, err[-300:])
    check("explore, a worker killed: named, and nothing written",
          re.search(r"kcsteer explore: worker [01] killed by signal 9\n", err)
          and re.search(r"kcsteer explore: a worker failed after [0-9]+ of 100000000 samples; no output written\n",
                        err) and not os.path.exists(out), err[-400:])
    # On standard output the rows already streamed stay: the marker ends them.
    with open(os.path.join(d, "stdout.csv"), "w") as f:
        p = subprocess.Popen([KCS, "explore", "specs/sedan-targets.yaml", "--samples", "100000000", "--jobs", "2",
                              "--progress"], cwd=ROOT, stdout=f, stderr=subprocess.PIPE, text=True)
        wait_for(p, r"explore: [1-9][0-9]*/")
        kids = children(p.pid)
        if kids:
            os.kill(min(kids), signal.SIGKILL)
        _, err = p.communicate(timeout=120)
    lines = open(os.path.join(d, "stdout.csv")).read().splitlines()
    m = re.search(r"kcsteer explore: a worker failed after ([0-9]+) of 100000000 samples; the output is incomplete\n",
                  err)
    check("explore to stdout, a worker killed: exit 3, the rows so far, then the marker",
          p.returncode == 3 and m and lines[-1] == f"# PARTIAL: a worker failed after {m.group(1)} of 100000000 samples"
          and len(lines) == int(m.group(1)) + 2, (p.returncode, lines[-1:], err[-300:]))


def main():
    with tempfile.TemporaryDirectory() as d:
        tap.run_in_dirs(d, test_samples_range, test_no_nan, test_same_bytes, test_temporary_bytes,
                        test_interrupted_stream, test_worker_killed, test_orphans)
    tap.emit(max_lines=8, last_lines=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

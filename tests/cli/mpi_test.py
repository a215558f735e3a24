#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer explore under Open MPI: `mpirun -np 2` gives the same rows and summary as one
# process and as --jobs 2 (results do not depend on the number of workers or ranks);
# `mpirun -np 1` exits 0; an interrupt stops the ranks with a marked partial output.
# usage: mpi_test.py KCSTEER SOURCE_ROOT      (TAP output; SKIP without mpirun)
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile

def ranks_of(pid):
    """The pids of the kcsteer processes that @p pid (mpirun) started."""
    out = []
    for name in os.listdir("/proc"):
        try:
            with open(f"/proc/{name}/stat") as f:
                st = f.read()
        except OSError:
            continue
        if st[st.index("(") + 1:st.rindex(")")] == "kcsteer" and int(st[st.rindex(")") + 2:].split()[1]) == pid:
            out.append(int(name))
    return out

def interrupted(mpirun, kcs, root, env, d, who):
    """SIGINT to the ranks (who="ranks") or SIGTERM to mpirun (who="mpirun") mid-run: the
    output holds the prefix 0..K-1 with the partial marker as its last line. Signalled
    ranks exit 130 and so does mpirun; signalled itself, Open MPI's mpirun terminates the
    ranks (SIGTERM, then SIGKILL after odls_base_sigkill_timeout, 1 s) and exits 1 by its
    own rule, so only the output is checked then."""
    out, summ = os.path.join(d, who + ".csv"), os.path.join(d, who + ".json")
    p = subprocess.Popen([mpirun, "-np", "2", kcs, "explore", "specs/sedan-targets.yaml", "--samples", "100000000",
                          "-o", out, "--summary", summ, "--progress"],
                         cwd=root, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen = ""
    while True:
        line = p.stderr.readline()
        seen += line
        # 3000 samples done: rank 1 has sent its first block, so it is under way too.
        if not line or re.search(r"explore: ([3-9][0-9]{3}|[0-9]{5,})/", line):
            break
    if who == "ranks":
        for r in ranks_of(p.pid):
            os.kill(r, signal.SIGINT)
    else:
        p.send_signal(signal.SIGTERM)
    err = seen + p.communicate(timeout=120)[1]
    lines = open(out).read().splitlines() if os.path.exists(out) else [""]
    m = re.fullmatch(r"# PARTIAL: interrupted after ([0-9]+) of 100000000 samples", lines[-1])
    n = int(m.group(1)) if m else -1
    idx = [int(l.split(",")[0]) for l in lines[1:-1]]
    res = [(f"interrupt ({who}): partial marker, rows 0..K-1", m and n > 0 and idx == list(range(n)),
            (lines[-1:], len(idx), err[-400:])),
           (f"interrupt ({who}): summary partial, done K",
            os.path.exists(summ) and json.load(open(summ))["partial"] is True
            and json.load(open(summ))["done"] == n, err[-400:])]
    if who == "ranks":
        res.append(("interrupt (ranks): mpirun exits 130", p.returncode == 130, (p.returncode, err[-400:])))
    return res

def main():
    kcs, root = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    mpirun = shutil.which("mpirun")
    if not mpirun:
        print("1..0 # SKIP mpirun not found (Debian package openmpi-bin)")
        return 0
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    results = []
    with tempfile.TemporaryDirectory() as d:
        def run(prefix, tag, extra=(), more_env=None):
            out, summ = os.path.join(d, tag + ".csv"), os.path.join(d, tag + ".json")
            cmd = prefix + [kcs, "explore", "specs/sedan-tolerance.yaml", "--samples", "5000",
                            "--method", "lhs", "--seed", "7", "-o", out, "--summary", summ, *extra]
            p = subprocess.run(cmd, cwd=root, env=dict(env, **(more_env or {})), capture_output=True, text=True,
                               timeout=300)
            return p.returncode, (open(out).read() if os.path.exists(out) else ""), \
                (open(summ).read() if os.path.exists(summ) else ""), p.stderr
        rc1, r1, s1, e1 = run([], "one")
        results.append(("one process", rc1 == 0 and r1.count("\n") == 5001, e1))
        rc2, r2, s2, e2 = run([mpirun, "-np", "2"], "mpi2")
        results.append(("mpirun -np 2 exits 0", rc2 == 0, e2[-500:]))
        results.append(("mpirun -np 2: identical rows", r1 == r2 and r1 != "", ""))
        results.append(("mpirun -np 2: identical summary", s1 == s2 and s1 != "", ""))
        rc3, r3, s3, e3 = run([], "jobs2", ("--jobs", "2"))
        results.append(("--jobs 2: identical rows and summary", rc3 == 0 and r3 == r1 and s3 == s1, e3))
        rc4, r4, s4, e4 = run([mpirun, "-np", "1"], "mpi1")
        results.append(("mpirun -np 1 exits 0 (MPI_Finalize on the fork path too)", rc4 == 0, e4[-500:]))
        results.append(("mpirun -np 1: identical rows and summary", r4 == r1 and s4 == s1 and r1 != "", ""))
        rc5, r5, s5, e5 = run([mpirun, "-np", "1"], "mpi1jobs2", ("--jobs", "2"))
        results.append(("mpirun -np 1 --jobs 2 (forked workers in a rank): exit 0, identical rows and summary",
                         rc5 == 0 and r5 == r1 and s5 == s1, e5[-500:]))
        # sedan-tolerance takes the batch path; the scalar path under 3 ranks gives the same bytes.
        rc6, r6, s6, e6 = run([mpirun, "-np", "3"], "mpi3scalar", more_env={"KCSTEER_EXPLORE_SCALAR": "1"})
        results.append(("mpirun -np 3, the scalar path: identical rows and summary",
                         rc6 == 0 and r6 == r1 and s6 == s1 and r1 != "", e6[-500:]))
        results += interrupted(mpirun, kcs, root, env, d, "ranks")
        results += interrupted(mpirun, kcs, root, env, d, "mpirun")
    print(f"1..{len(results)}")
    for i, (name, ok, detail) in enumerate(results, 1):
        print(f"{'ok' if ok else 'not ok'} {i} - {name}")
        if not ok and detail:
            for line in str(detail).splitlines()[-8:]:
                print(f"# {line}")
    return 0

if __name__ == "__main__":
    sys.exit(main())

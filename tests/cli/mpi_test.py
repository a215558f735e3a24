#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer explore under Open MPI: `mpirun -np 2` gives the same rows and summary as one
# process and as --jobs 2 (results do not depend on the number of workers or ranks).
# usage: mpi_test.py KCSTEER SOURCE_ROOT      (TAP output; SKIP without mpirun)
import os
import shutil
import subprocess
import sys
import tempfile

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
        def run(prefix, tag, extra=()):
            out, summ = os.path.join(d, tag + ".csv"), os.path.join(d, tag + ".json")
            cmd = prefix + [kcs, "explore", "specs/sedan-tolerance.yaml", "--samples", "5000",
                            "--method", "lhs", "--seed", "7", "-o", out, "--summary", summ, *extra]
            p = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=300)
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
    print(f"1..{len(results)}")
    for i, (name, ok, detail) in enumerate(results, 1):
        print(f"{'ok' if ok else 'not ok'} {i} - {name}")
        if not ok and detail:
            for line in detail.splitlines()[-8:]:
                print(f"# {line}")
    return 0

if __name__ == "__main__":
    sys.exit(main())

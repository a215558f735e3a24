"""The TAP side of the tests in tests/cli: test points recorded as they are checked, the
kcsteer command line (behind $KCS_WRAP), and the plan and points printed at the end.

    from tap import check, results
    check("budget exits 0", rc == 0, err)   # the detail is printed when the point fails
    ...
    tap.emit()                              # 1..N, ok/not ok lines, # detail lines
"""
import os
import shlex
import subprocess

results = []  # (name, ok, detail), in the order checked
todos = {}    # index in results -> reason: a point marked TODO (known, not yet fixed)


def check(name, cond, detail="", todo=None):
    """Record one test point; @p detail (any value) is shown under it when it fails. With
    @p todo (the reason) the point is a TAP TODO: its failure does not fail the test and
    its detail is shown either way."""
    if todo:
        todos[len(results)] = todo
    results.append((name, bool(cond), detail))
    return bool(cond)


def kcs_command(exe, *args):
    """The kcsteer command line, behind $KCS_WRAP (e.g. valgrind) when it is set."""
    return shlex.split(os.environ.get("KCS_WRAP", "")) + [exe, *args]


def run(exe, *args, cwd=None, timeout=300):
    """Run kcsteer @p exe with @p args, stdin empty: (exit status, stdout, stderr) as text.
    The timeout is a hang guard, not a limit on speed."""
    p = subprocess.run(kcs_command(exe, *args), cwd=cwd, stdin=subprocess.DEVNULL,
                       capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def run_tests(*tests):
    """Call each test function; an exception (a crash, a hang, bad JSON) is a failed point
    named after the function, not a test-runner error."""
    for t in tests:
        try:
            t()
        except Exception as e:  # noqa: BLE001 - any failure of the test is reported
            results.append((t.__name__, False, repr(e)))


def run_in_dirs(parent, *tests):
    """Call each test function with a fresh folder of its own, @p parent/<its name>; an
    exception is a failed point named after the function, as in run_tests()."""
    for t in tests:
        sub = os.path.join(parent, t.__name__)
        os.mkdir(sub)
        try:
            t(sub)
        except Exception as e:  # noqa: BLE001 - a crash in one test is a failure, not the end
            check(t.__name__, False, repr(e))


def failed():
    """The number of points that failed (a TODO point's failure does not count)."""
    return sum(1 for i, (_, ok, _) in enumerate(results) if not ok and i not in todos)


def emit(max_lines=40, last_lines=False, skips=()):
    """Print the plan and every point: the detail of a failed one as # lines, at most
    @p max_lines of them (its last ones with @p last_lines); then each (name, reason) of
    @p skips as a skipped point. Returns the number of points that failed."""
    print(f"1..{len(results) + len(skips)}")
    n = 0
    for name, ok, detail in results:
        n += 1
        if name.startswith("# SKIP"):  # a point recorded as skipped, reason in its name
            print(f"ok {n} {name}")
            continue
        todo = todos.get(n - 1)
        print(f"{'ok' if ok else 'not ok'} {n} - {name}" + (f" # TODO {todo}" if todo else ""))
        if (ok and not todo) or detail is None or detail == "":
            continue
        lines = str(detail).splitlines()
        for line in lines[-max_lines:] if last_lines else lines[:max_lines]:
            print(f"# {line}")
    for name, reason in skips:
        n += 1
        print(f"ok {n} - {name} # SKIP {reason}")
    return failed()

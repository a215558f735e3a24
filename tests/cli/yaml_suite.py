#!/usr/bin/env python3
"""The official YAML test suite as hostile input to `kcsteer check` (TAP).

usage: yaml_suite.py KCSTEER SUITE_DIR [--list]

The suite is looked for in $KCS_YAML_TEST_SUITE when that is set (a relative path is
taken from $KCS_SOURCE_ROOT, else from the current directory), otherwise in SUITE_DIR
(meson passes ../shared/yaml-test-suite beside the source root). When it is absent the
test is a TAP skip that says where it looked and how to point it elsewhere.

Every case directory (one holding in.yaml; a file named `error` marks invalid YAML)
is fed to `KCSTEER check --format json CASE/in.yaml`. For every case:
  * exit status exactly 1 (no case is a valid design), no signal, no hang (a 60 s guard);
  * the first stderr line is located: `CASE/in.yaml:LINE:COL: error: `;
  * no sanitizer output on stderr.
The first diagnostic's `kind` in the JSON on stdout tells a YAML syntax error from a
schema error. libyaml 0.2.5 accepts some invalid YAML and rejects some valid YAML; the
cases where the classification differs from the suite's are listed in
yaml_suite_known.txt (next to this script), and the observed list must match it
exactly so that a change in behaviour is noticed.

--list prints the observed deviations in the yaml_suite_known.txt format instead.
"""
import concurrent.futures
import json
import os
import re
import subprocess
import sys
from tap import kcs_command

TIMEOUT = 60  # a hang guard, not a speed limit: a busy machine stretches the clock
SANITIZER = ("ERROR: AddressSanitizer", "runtime error:", "LeakSanitizer")
SYNTAX_KIND = "YAML syntax error"
KNOWN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "yaml_suite_known.txt")
# Deviation classes in yaml_suite_known.txt.
ACCEPTS_INVALID = "accepts-invalid"   # suite says `error`, kcsteer reports no syntax error
REJECTS_VALID = "rejects-valid"       # suite says valid, kcsteer reports a syntax error


def find_cases(suite):
    cases = []
    for dirpath, dirnames, filenames in os.walk(suite):
        dirnames.sort()
        if "in.yaml" in filenames:
            cases.append(os.path.relpath(dirpath, suite))
    return sorted(cases)


def title(suite, case):
    for c in (case, os.path.dirname(case)):
        p = os.path.join(suite, c, "===")
        if c and os.path.isfile(p):
            with open(p, encoding="utf-8", errors="replace") as f:
                return f.read().strip()
    return ""


COMMAND = "check"
ENV_SUITE = "KCS_YAML_TEST_SUITE"


def run_case(exe, suite, case):
    path = os.path.join(suite, case, "in.yaml")
    invalid = os.path.exists(os.path.join(suite, case, "error"))
    problems = []
    kind = message = None
    try:
        r = subprocess.run(kcs_command(exe, COMMAND, "--format", "json", path), stdin=subprocess.DEVNULL,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return case, invalid, None, None, ["hung: killed by the %d s hang guard" % TIMEOUT]
    err = r.stderr.decode("utf-8", "backslashreplace")
    if r.returncode < 0:
        problems.append("killed by signal %d" % -r.returncode)
    elif r.returncode == 0:
        problems.append("exit status 0: accepted as a valid design")
    elif r.returncode != 1:
        problems.append("exit status %d (expected 1)" % r.returncode)
    first = err.split("\n", 1)[0]
    if not re.match(re.escape(path) + r":\d+:\d+: error: ", first):
        problems.append("first stderr line has no location: %r" % first[:300])
    for s in SANITIZER:
        if s in err:
            problems.append("sanitizer output (%s):" % s)
            problems.extend("  " + l for l in err.splitlines()[:40])
            break
    try:
        doc = json.loads(r.stdout.decode("utf-8", "replace"))
        diags = doc.get("diagnostics") or []
        if doc.get("valid") is not False:
            problems.append("JSON says valid=%r" % doc.get("valid"))
        if diags:
            kind, message = diags[0].get("kind"), diags[0].get("message")
        else:
            problems.append("JSON output lists no diagnostics")
    except (ValueError, AttributeError) as e:
        problems.append("stdout is not the JSON report: %s" % e)
    return case, invalid, kind, message, problems


def deviation(invalid, kind):
    if kind is None:
        return None
    syntax = kind == SYNTAX_KIND
    if invalid and not syntax:
        return ACCEPTS_INVALID
    if not invalid and syntax:
        return REJECTS_VALID
    return None


def read_known():
    known = {}
    with open(KNOWN, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.split(None, 2)
            if len(parts) < 3 or parts[0] not in (ACCEPTS_INVALID, REJECTS_VALID):
                raise SystemExit("%s:%d: expected 'CLASS CASE reason'" % (KNOWN, n))
            known[parts[1]] = parts[0]
    return known


def suite_dir(default):
    """$KCS_YAML_TEST_SUITE (relative to $KCS_SOURCE_ROOT when that is set), else @default."""
    env = os.environ.get(ENV_SUITE, "")
    if not env:
        return default
    return os.path.join(os.environ.get("KCS_SOURCE_ROOT", os.getcwd()), env)


def main():
    global COMMAND
    argv = sys.argv[1:]
    if "--command" in argv:
        k = argv.index("--command")
        COMMAND = argv[k + 1]
        del argv[k:k + 2]
    args = [a for a in argv if a != "--list"]
    listing = "--list" in argv
    if len(args) != 2:
        print("usage: yaml_suite.py KCSTEER SUITE_DIR [--command check|check-spec] [--list]",
              file=sys.stderr)
        print("1..0 # SKIP bad arguments")
        return 0
    exe, suite = os.path.abspath(args[0]), suite_dir(args[1])
    if not os.path.isdir(suite):
        print("1..0 # SKIP yaml-test-suite not found at %s (set KCS_YAML_TEST_SUITE to a "
              "checkout of https://github.com/yaml/yaml-test-suite, data branch)" % suite)
        return 0
    cases = find_cases(suite)
    jobs = max(2, min(16, os.cpu_count() or 2))
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        results = list(pool.map(lambda c: run_case(exe, suite, c), cases))

    if listing:
        for case, invalid, kind, message, _ in results:
            d = deviation(invalid, kind)
            if d:
                t = title(suite, case)
                if d == ACCEPTS_INVALID:
                    why = "libyaml accepts this invalid YAML (%s); kcsteer then says: %s" % (t, message)
                else:
                    why = "libyaml rejects this valid YAML (%s): %s" % (t, message)
                print("%s %s %s" % (d, case, why))
        return 0

    known = read_known()
    n_syntax_invalid = n_dev = 0
    print("1..%d" % (len(results) + 1))
    for i, (case, invalid, kind, _, problems) in enumerate(results, 1):
        d = deviation(invalid, kind)
        k = known.get(case)
        if d != k:
            if d is None:
                problems.append("listed in yaml_suite_known.txt as %s, but now classified as "
                                "the suite says (first diagnostic kind: %r)" % (k, kind))
            else:
                problems.append("%s (first diagnostic kind %r) but not listed so in "
                                "yaml_suite_known.txt%s" % (d, kind, " (listed as %s)" % k if k else ""))
        n_dev += d is not None
        n_syntax_invalid += invalid and kind == SYNTAX_KIND
        label = "%s%s" % (case, " (invalid YAML)" if invalid else "")
        print("%s %d - %s" % ("not ok" if problems else "ok", i, label))
        for p in problems:
            print("# " + p)
    seen = {r[0] for r in results}
    stale = sorted(c for c in known if c not in seen)
    n = len(results) + 1
    print("%s %d - yaml_suite_known.txt lists only existing cases" % ("not ok" if stale else "ok", n))
    for c in stale:
        print("# no such case: %s" % c)
    print("# %d cases (%d invalid YAML, %d of them reported as syntax errors); %d known deviations"
          % (len(results), sum(r[1] for r in results), n_syntax_invalid, n_dev))
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Resource limits: hostile design files generated at run time (in a temporary directory,
# never in the source tree) through `kcsteer check`. Every case must exit 1 with located
# diagnostics (every stderr line `FILE:LINE:COL: error|note: ` or `FILE: error|note: `),
# within 10 s, under a 1 GiB address-space limit, and not crash. (An AddressSanitizer build
# cannot start under the limit: there it is dropped and the time limit is 30 s.)
# usage: limits.py KCSTEER SOURCE_ROOT [CASE...]     (TAP output)
# Cases listed in KNOWN are reported as TAP TODO (expected failures, with the reason) until
# the loader handles them; one that starts passing is an unexpected pass and fails the test.
# Not run under KCS_WRAP (valgrind): the time and memory bounds are the point here.
import os
import re
import resource
import subprocess
import sys
import tempfile
import threading
import time

TIMEOUT = 10.0
MEMORY = 1 << 30
MAX_DESIGN = 8 << 20  # src/design_yaml.c MAX_FILE_BYTES

# case name -> why it fails today (reported as TAP TODO). None at present: the underflow
# (5eaf24a) and many-anchors (1a9098d) cases were fixed in the loader.
KNOWN = {}


def design(root):
    with open(os.path.join(root, "designs", "buick-1949.yaml"), encoding="utf-8") as f:
        return f.read()


def replace_line(text, key, value):
    """Replace the value of the (first) line `  key: ...`."""
    new, n = re.subn(r"(?m)^(\s*%s:) .*$" % re.escape(key), lambda m: m.group(1) + " " + value,
                     text, count=1)
    assert n == 1, key
    return new


def laughs_lists(levels=10, width=10):
    """Flow lists &l0 .. &l{levels-2}, each of `width` aliases of the one before."""
    items = ["&l0 [%s]" % ", ".join(["lol"] * width)]
    for i in range(1, levels - 1):
        items.append("&l%d [%s]" % (i, ", ".join(["*l%d" % (i - 1)] * width)))
    return items


def cases(root):
    """Yield (name, data, expected text, kind) one at a time: the data of all cases is ~60 MB."""
    base = design(root)
    lists = laughs_lists()
    top = "l8"
    many = "[%s]" % ", ".join(["*%s" % top] * 10)

    def add(name, data, expect=None, path_kind="file"):
        return name, data, expect, path_kind

    # Billion laughs: 10^9 leaves if aliases were expanded.
    yield add("billion-laughs-valve-torque",
        base + "steering:\n  valve_curve:\n    torque: [%s, %s]\n    pressure: %s\n" % (", ".join(lists), many, many),
        "steering.valve_curve.torque")
    yield add("billion-laughs-under-description",
        replace_line(base, "description", "[%s]" % ", ".join(lists))
        + "steering:\n  valve_curve:\n    torque: *%s\n    pressure: *%s\n" % (top, top),
        "description: expected text")
    yield add("billion-laughs-unknown-key", base + "lol: [%s, %s]\n" % (", ".join(lists), many),
        "unknown key 'lol'")
    maps = ["l0: &m0 {a: lol, b: lol, c: lol, d: lol, e: lol, f: lol, g: lol, h: lol, i: lol}"]
    for i in range(1, 10):
        maps.append("l%d: &m%d {%s}" % (i, i, ", ".join("%s: *m%d" % (k, i - 1) for k in "abcdefghi")))
    yield add("billion-laughs-mappings-unknown-keys", base + "\n".join(maps) + "\n", "unknown key 'l0'")
    yield add("billion-laughs-alias-as-key",
        base + "junk: [%s]\nvehicle2:\n  *%s : 1\n" % (", ".join(lists), top), "unknown key")
    yield add("billion-laughs-as-front-axle",
        replace_line(replace_line(base, "description", "[%s]" % ", ".join(lists)),
                     "axle_cornering_stiffness", "*%s" % top),
        "front.axle_cornering_stiffness: expected a number, got a list")

    # Nesting: the loader refuses more than 32 levels before composing the document.
    deep = "nesting deeper than 32 levels"
    yield add("deep-flow-lists", base + "junk: " + "[" * 100000 + "]" * 100000 + "\n", deep)
    yield add("deep-flow-mappings", base + "junk: " + "{a: " * 50000 + "1" + "}" * 50000 + "\n", deep)
    yield add("deep-flow-under-known-key", replace_line(base, "mass", "[" * 100000 + "]" * 100000), deep)
    yield add("deep-block-mappings", base + "".join("  " * i + "a:\n" for i in range(1000)) + "  " * 1000
        + "1\n", deep)
    yield add("deep-block-lists", base + "junk:\n" + "- " * 100000 + "x\n", deep)
    yield add("deep-nesting-unclosed", base + "junk: " + "[" * 100000 + "\n", None)

    # Size: refused before reading (a regular file) or after the limit (a pipe).
    yield add("file-100MB", None, "file is too large", "sparse-100MB")
    yield add("pipe-100MB", None, "file is too large", "pipe-100MB")
    yield add("file-8MB-plus-1", None, "file is too large", "file-limit-plus-1")
    yield add("scalar-5MB-whole-file", "x" * (5 << 20), "expected a mapping")
    yield add("scalar-5MB-mass", replace_line(base, "mass", "1" * (5 << 20)), "vehicle.mass")
    yield add("scalar-5MB-quoted-name", replace_line(base, "name", '"' + "y" * (5 << 20) + '"')
        + "bogus: 1\n", "unknown key 'bogus'")
    # libyaml refuses a plain key longer than 1024 characters (YAML's simple-key limit).
    yield add("key-5MB", base + "k" * (5 << 20) + ": 1\n", "could not find expected ':'")
    yield add("key-5MB-explicit", base + "? " + "k" * (5 << 20) + "\n: 1\n", "unknown key")
    yield add("nodes-8MB-list", base + "junk:\n" + "- 1\n" * ((MAX_DESIGN - len(base) - 16) // 4),
        "unknown key 'junk'")
    yield add("many-aliases", base + "junk:\n- &a [1]\n" + "- *a\n" * ((MAX_DESIGN - len(base) - 32) // 5),
        "unknown key 'junk'")
    # libyaml's composer checks every new anchor against all earlier ones (quadratic: 120000
    # anchors took minutes), so the loader refuses more than 1000; each alias is looked up
    # among them, which stays linear in the file size.
    yield add("many-anchors", base + "junk:\n" + "".join("- &a%d x\n" % i for i in range(120000)),
        "more than 1000 anchors")
    yield add("anchors-1000-aliases-1M", base + "junk:\n" + "".join("- &a%d x\n" % i for i in range(1000))
        + "- *a999\n" * ((MAX_DESIGN - len(base) - 20000) // 8), "unknown key 'junk'")

    # Bytes that are not text.
    b = base.encode()
    mid = b.index(b"vehicle:")
    yield add("nul-byte-raw", b[:mid] + b"\0" + b[mid:], "control characters are not allowed")
    yield add("nul-bytes-1MB", b"\0" * (1 << 20), "control characters are not allowed")
    yield add("nul-escape-in-key", base + '"ma\\0ss": 1\n', "NUL byte")
    yield add("nul-escape-in-name", replace_line(base, "name", '"a\\0b"'), "NUL byte")
    for label, bad in (("ff", b"\xff\xfe"), ("overlong", b"\xc0\xaf"), ("surrogate", b"\xed\xa0\x80"),
                       ("truncated-at-eof", b"\xe2\x82")):
        if label == "truncated-at-eof":
            data = b + b"junk: " + bad
        else:
            data = b[:mid] + b"name2: a" + bad + b"b\n" + b[mid:]
        yield add("invalid-utf8-" + label, data, "invalid")
    yield add("utf16-bom-with-utf8-text", b"\xff\xfe" + b, None)

    # Numbers.
    for v in ("1e999", "-1e999", "nan", ".nan", ".inf", "0x1p3", "-0", "1e-400", "1e-320 t"):
        yield add("number-mass-" + v.replace(" ", "-"), replace_line(base, "mass", v), "vehicle.mass")
    # Underflow is refused like overflow (1e-400 was once read as 0 where any value goes).
    yield add("underflow-1e-400-any-range",
        base.replace("front:\n", "front:\n  lateral_force_steer: 1e-400 deg/kN\n", 1),
        "front.lateral_force_steer")

    # Repetition: findings are capped at KCS_DIAG_MAX, the rest counted.
    yield add("key-repeated-100000", base.replace("  mass: 2.045 t\n", "  mass: 2.045 t\n" * 100000, 1),
        "duplicate key 'vehicle.mass'")
    yield add("unknown-key-repeated-100000", base + "lateral_stifness: 1\n" * 100000, "unknown key")
    yield add("mapping-100000-keys", base + "junk:\n" + "".join("  k%d: %d\n" % (i, i) for i in range(100000)),
        "unknown key 'junk'")


MEMORY_LIMIT = [True]  # off for an AddressSanitizer build: its shadow memory needs ~15 TiB of address space


def limit_memory():
    if MEMORY_LIMIT[0]:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def probe_memory_limit(exe, root):
    """Keep the address-space limit unless the binary cannot even start under it (ASan)."""
    good = os.path.join(root, "designs", "buick-1949.yaml")
    r = subprocess.run([exe, "check", good], stdin=subprocess.DEVNULL, capture_output=True,
                       preexec_fn=limit_memory, timeout=60)
    if r.returncode != 0 and b"Sanitizer" in r.stderr:
        global TIMEOUT
        MEMORY_LIMIT[0] = False
        TIMEOUT *= 3
        return ("# sanitizer build: no address-space limit (ASan reserves ~15 TiB of shadow), "
                "time limit %.0f s" % TIMEOUT)
    return None


def run_check(exe, path, stdin_data=None):
    """Run `exe check path`; returns (status, stdout, stderr, seconds, max RSS in KiB)."""
    p = subprocess.Popen([exe, "check", path], stdin=subprocess.PIPE if stdin_data else subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=limit_memory)
    got = {}

    def drain(name, stream):
        got[name] = stream.read()

    threads = [threading.Thread(target=drain, args=(n, s)) for n, s in (("out", p.stdout), ("err", p.stderr))]
    if stdin_data:
        def feed():
            try:
                for i in range(0, len(stdin_data), 1 << 16):
                    p.stdin.write(stdin_data[i:i + (1 << 16)])
                p.stdin.close()
            except (BrokenPipeError, ValueError):
                pass
        threads.append(threading.Thread(target=feed))
    for t in threads:
        t.start()
    start = time.monotonic()
    killed = False
    while True:
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid:
            break
        if time.monotonic() - start > TIMEOUT:
            p.kill()
            killed = True
            pid, status, ru = os.wait4(p.pid, 0)
            break
        time.sleep(0.005)
    elapsed = time.monotonic() - start
    p.returncode = os.waitstatus_to_exitcode(status)
    for t in threads:
        t.join()
    return (None if killed else p.returncode), got.get("out", b""), got.get("err", b""), elapsed, ru.ru_maxrss


def main():
    if len(sys.argv) < 3:
        print("usage: limits.py KCSTEER SOURCE_ROOT [CASE...]", file=sys.stderr)
        print("1..0 # SKIP bad arguments")
        return 0
    exe, root = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    only = set(sys.argv[3:])
    note = probe_memory_limit(exe, root)
    if note:
        print(note)
    n = 0
    with tempfile.TemporaryDirectory(prefix="kcs-limits-") as tmp:
        for name, data, expect, kind in cases(root):
            if only and name not in only:
                continue
            n += 1
            path = os.path.join(tmp, name + ".yaml")
            stdin_data = None
            if kind == "sparse-100MB":
                with open(path, "wb") as f:
                    f.truncate(100 << 20)
            elif kind == "file-limit-plus-1":
                with open(path, "wb") as f:
                    f.write(b"#" * MAX_DESIGN + b"\n")
            elif kind == "pipe-100MB":
                path = "/dev/stdin"
                stdin_data = (b"junk: " + b"x" * 1000 + b"\n") * (100 << 10)
            else:
                with open(path, "wb") as f:
                    f.write(data.encode("utf-8") if isinstance(data, str) else data)
            rc, out, err, secs, rss = run_check(exe, path, stdin_data)
            text = err.decode("utf-8", "backslashreplace")
            problems = []
            if rc is None:
                problems.append("killed after %.0f s (time limit)" % TIMEOUT)
            elif rc < 0:
                problems.append("killed by signal %d" % -rc)
            elif rc != 1:
                problems.append("exit status %d (expected 1)" % rc)
            lines = text.splitlines()
            if rc is not None and not lines:
                problems.append("no diagnostic on stderr")
            located = re.compile(re.escape(path) + r"(:\d+:\d+)?: (error|note): ")
            for line in lines:
                if not located.match(line):
                    problems.append("stderr line not located: %r" % line[:200])
                    break
            if expect and rc is not None and expect not in text:
                problems.append("no diagnostic mentions %r" % expect)
            if kind in ("sparse-100MB", "pipe-100MB", "file-limit-plus-1") and secs > 2.0:
                problems.append("took %.1f s to refuse an oversized input" % secs)
            status = "not ok" if problems else "ok"
            mark = ""
            if name in KNOWN:
                mark = " # TODO " + KNOWN[name]
            first = lines[0][len(path):] if lines else ""
            # The RSS includes the forked python before the exec: an upper bound.
            print("%s %d - %s (%.2f s, max RSS <= %d MiB)%s" % (status, n, name, secs, rss // 1024,
                                                                mark))
            print("# %s" % first[:200])
            for p in problems:
                print("# " + p)
            sys.stdout.flush()
            if os.path.exists(path) and path.startswith(tmp):
                os.unlink(path)
            data = None
    print("1..%d" % n)
    return 0


if __name__ == "__main__":
    sys.exit(main())

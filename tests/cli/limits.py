#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Resource limits: hostile design files generated at run time (in a temporary directory,
# never in the source tree) through `kcsteer check`. Every case must exit 1 with located
# diagnostics (every stderr line `FILE:LINE:COL: error|note: ` or `FILE: error|note: `),
# under a 1 GiB address-space limit, and not crash. (An AddressSanitizer build cannot start
# under the limit: there it is dropped.)
# Time is not bounded by the clock, which a busy machine stretches: the cases that scale
# (big lists, many aliases, long scalars) are also run at a quarter of their size, and the CPU time of the
# full case over the quarter one, less the start-up cost, must stay below 8 (4 when linear, 16
# when quadratic). Oversized inputs must be refused without being read: the size in the
# message comes from stat(2), and a pipe is read no further than the limit (the bytes the
# writer got rid of are counted). The only clock is a hang guard of 120 s per run.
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

HANG_GUARD = 120.0  # wall-clock seconds: only a hang is caught by the clock
MAX_RATIO = 8.0     # cpu(N) / cpu(N/4): 4 for linear work, 16 for quadratic (a wide gap:
                    # CPU times of a few tenths of a second vary by tens of % under load)
MEASURABLE = 0.1    # CPU seconds above start-up below which no trend is judged
MEMORY = 1 << 30
MAX_DESIGN = 8 << 20  # src/design/design_yaml.c MAX_FILE_BYTES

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
    for name in ("scalar-5MB-whole-file", "scalar-5MB-mass", "scalar-5MB-quoted-name"):
        yield add(name, *scalable(base, name, 1.0))
    # libyaml refuses a plain key longer than 1024 characters (YAML's simple-key limit).
    yield add("key-5MB", base + "k" * (5 << 20) + ": 1\n", "could not find expected ':'")
    for name in ("key-5MB-explicit", "nodes-8MB-list", "many-aliases"):
        yield add(name, *scalable(base, name, 1.0))
    # libyaml's composer checks every new anchor against all earlier ones (quadratic: 120000
    # anchors took minutes), so the loader refuses more than 1000; each alias is looked up
    # among them, which stays linear in the file size.
    yield add("many-anchors", base + "junk:\n" + "".join("- &a%d x\n" % i for i in range(120000)),
        "more than 1000 anchors")
    yield add("anchors-1000-aliases-1M", *scalable(base, "anchors-1000-aliases-1M", 1.0))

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
    for name in ("key-repeated-100000", "unknown-key-repeated-100000", "mapping-100000-keys"):
        yield add(name, *scalable(base, name, 1.0))


SCALABLE = ("scalar-5MB-whole-file", "scalar-5MB-mass", "scalar-5MB-quoted-name", "key-5MB-explicit",
            "nodes-8MB-list", "many-aliases", "anchors-1000-aliases-1M", "key-repeated-100000",
            "unknown-key-repeated-100000", "mapping-100000-keys")


def scalable(base, name, scale):
    """(data, expected text) of a case whose size is @scale times the full one."""
    def n(full):
        return max(1, int(full * scale))
    if name == "scalar-5MB-whole-file":
        return "x" * n(5 << 20), "expected a mapping"
    if name == "scalar-5MB-mass":
        return replace_line(base, "mass", "1" * n(5 << 20)), "vehicle.mass"
    if name == "scalar-5MB-quoted-name":
        return replace_line(base, "name", '"' + "y" * n(5 << 20) + '"') + "bogus: 1\n", "unknown key 'bogus'"
    if name == "key-5MB-explicit":
        return base + "? " + "k" * n(5 << 20) + "\n: 1\n", "unknown key"
    if name == "nodes-8MB-list":
        return base + "junk:\n" + "- 1\n" * n((MAX_DESIGN - len(base) - 16) // 4), "unknown key 'junk'"
    if name == "many-aliases":
        return (base + "junk:\n- &a [1]\n" + "- *a\n" * n((MAX_DESIGN - len(base) - 32) // 5),
                "unknown key 'junk'")
    if name == "anchors-1000-aliases-1M":
        return (base + "junk:\n" + "".join("- &a%d x\n" % i for i in range(1000))
                + "- *a999\n" * n((MAX_DESIGN - len(base) - 20000) // 8), "unknown key 'junk'")
    if name == "key-repeated-100000":
        return (base.replace("  mass: 2.045 t\n", "  mass: 2.045 t\n" * n(100000), 1),
                "duplicate key 'vehicle.mass'")
    if name == "unknown-key-repeated-100000":
        return base + "lateral_stifness: 1\n" * n(100000), "unknown key"
    if name == "mapping-100000-keys":
        return (base + "junk:\n" + "".join("  k%d: %d\n" % (i, i) for i in range(n(100000))),
                "unknown key 'junk'")
    raise KeyError(name)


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
        MEMORY_LIMIT[0] = False
        return "# sanitizer build: no address-space limit (ASan reserves ~15 TiB of shadow)"
    return None


def run_check(exe, path, stdin_data=None):
    """Run `exe check path`; returns (status or None when killed by the hang guard, stdout,
    stderr, wall seconds, CPU seconds, max RSS in KiB, bytes of stdin_data written)."""
    p = subprocess.Popen([exe, "check", path], stdin=subprocess.PIPE if stdin_data else subprocess.DEVNULL,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=limit_memory)
    got = {"fed": 0}

    def drain(name, stream):
        got[name] = stream.read()

    threads = [threading.Thread(target=drain, args=(n, s)) for n, s in (("out", p.stdout), ("err", p.stderr))]
    if stdin_data:
        def feed():
            try:
                for i in range(0, len(stdin_data), 1 << 16):
                    p.stdin.write(stdin_data[i:i + (1 << 16)])
                    p.stdin.flush()
                    got["fed"] = i + len(stdin_data[i:i + (1 << 16)])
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
        if time.monotonic() - start > HANG_GUARD:
            p.kill()
            killed = True
            pid, status, ru = os.wait4(p.pid, 0)
            break
        time.sleep(0.005)
    elapsed = time.monotonic() - start
    p.returncode = os.waitstatus_to_exitcode(status)
    for t in threads:
        t.join()
    cpu = ru.ru_utime + ru.ru_stime
    return ((None if killed else p.returncode), got.get("out", b""), got.get("err", b""), elapsed, cpu,
            ru.ru_maxrss, got["fed"])


def write_case(tmp, name, data, kind):
    """Create the input of a case; returns (path, data to feed on stdin or None)."""
    path = os.path.join(tmp, name + ".yaml")
    if kind == "sparse-100MB":
        with open(path, "wb") as f:
            f.truncate(100 << 20)
    elif kind == "file-limit-plus-1":
        with open(path, "wb") as f:
            f.write(b"#" * MAX_DESIGN + b"\n")
    elif kind == "pipe-100MB":
        return "/dev/stdin", (b"junk: " + b"x" * 1000 + b"\n") * (100 << 10)
    else:
        with open(path, "wb") as f:
            f.write(data.encode("utf-8") if isinstance(data, str) else data)
    return path, None


# Oversized inputs: a regular file is refused by its size (stat), so the message gives the
# exact size, which reading would only learn past the limit; a pipe is read to the limit.
REFUSED_BY_SIZE = {"sparse-100MB": "(%d bytes; at most %d)" % (100 << 20, MAX_DESIGN),
                   "file-limit-plus-1": "(%d bytes; at most %d)" % (MAX_DESIGN + 1, MAX_DESIGN)}
PIPE_SLACK = 4 << 20  # pipe buffers and the writer's last chunk


def problems_of(path, kind, expect, result):
    rc, out, err, secs, cpu, rss, fed = result
    text = err.decode("utf-8", "backslashreplace")
    problems = []
    if rc is None:
        problems.append("hung: killed by the %.0f s hang guard" % HANG_GUARD)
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
    if kind in REFUSED_BY_SIZE and rc is not None and REFUSED_BY_SIZE[kind] not in text:
        problems.append("not refused by its size: no %r in the message" % REFUSED_BY_SIZE[kind])
    if kind == "pipe-100MB" and fed > MAX_DESIGN + PIPE_SLACK:
        problems.append("read %d bytes of the pipe (the limit is %d)" % (fed, MAX_DESIGN))
    return problems, lines


def scaling(exe, root, tmp, names, n, full_cpu):
    """Each scalable case at a quarter of its size: CPU time ratio full / quarter, less start-up."""
    base = design(root)
    good = os.path.join(root, "designs", "buick-1949.yaml")
    startup = min(run_check(exe, good)[4] for _ in range(3))
    for name in names:
        half_path, _ = write_case(tmp, name + "-quarter", scalable(base, name, 0.25)[0], "file")
        full_path, _ = write_case(tmp, name, scalable(base, name, 1.0)[0], "file")
        # The least of three runs of each: load on the machine only ever adds CPU time.
        half = min(run_check(exe, half_path)[4] for _ in range(3))
        full = min([full_cpu[name]] + [run_check(exe, full_path)[4] for _ in range(2)])
        os.unlink(half_path)
        os.unlink(full_path)
        n += 1
        work_full, work_half = full - startup, half - startup
        if work_full < MEASURABLE:
            print("ok %d - %s scales: %.3f s CPU at full size, too little to show a trend"
                  % (n, name, full))
            continue
        ratio = work_full / max(work_half, 1e-3)
        print("%s %d - %s scales: CPU %.3f s at full size, %.3f s at a quarter, start-up %.3f s: "
              "ratio %.2f (< %.0f)" % ("ok" if ratio < MAX_RATIO else "not ok", n, name, full, half,
                                       startup, ratio, MAX_RATIO))
        sys.stdout.flush()
    return n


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
    full_cpu = {}
    with tempfile.TemporaryDirectory(prefix="kcs-limits-") as tmp:
        for name, data, expect, kind in cases(root):
            if only and name not in only:
                continue
            n += 1
            path, stdin_data = write_case(tmp, name, data, kind)
            data = None
            result = run_check(exe, path, stdin_data)
            problems, lines = problems_of(path, kind, expect, result)
            secs, cpu, rss = result[3], result[4], result[5]
            full_cpu[name] = cpu
            mark = " # TODO " + KNOWN[name] if name in KNOWN else ""
            first = lines[0][len(path):] if lines else ""
            # The RSS includes the forked python before the exec: an upper bound.
            print("%s %d - %s (%.2f s, %.2f s CPU, max RSS <= %d MiB)%s"
                  % ("not ok" if problems else "ok", n, name, secs, cpu, rss // 1024, mark))
            print("# %s" % first[:200])
            for p in problems:
                print("# " + p)
            sys.stdout.flush()
            if os.path.exists(path) and path.startswith(tmp):
                os.unlink(path)
        n = scaling(exe, root, tmp, [c for c in SCALABLE if c in full_cpu], n, full_cpu)
    print("1..%d" % n)
    return 0


if __name__ == "__main__":
    sys.exit(main())

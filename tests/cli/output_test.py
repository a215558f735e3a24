#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# End-to-end tests of where kcsteer writes (README "Output files"): an output that is an
# input is refused (exit 4, both named, nothing changed); -o through a symbolic link writes
# the link's target and keeps the link; a dangling link or a directory is refused;
# /dev/stdout and links to /proc/self/fd/N are written in place; a full device is exit 4
# (optimise -o /dev/full, --help > /dev/full); names of 245-255 bytes work; a FIFO input
# is refused without blocking. Every case runs in a fresh temporary directory.
# usage: output_test.py KCSTEER SOURCE_ROOT       (TAP output)
import os
import shutil
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SEDAN = os.path.join(ROOT, "designs", "sedan.yaml")
BUICK = os.path.join(ROOT, "designs", "buick-1949.yaml")
SPEC = os.path.join(ROOT, "specs", "sedan-targets.yaml")
ENOSPC = os.strerror(28)  # "No space left on device"


def kcs_command(*args):
    """The kcsteer command line, behind $KCS_WRAP when it is set."""
    return tap.kcs_command(KCS, *args)


def run(*args, cwd=ROOT, stdout=subprocess.PIPE):
    # 60 s is a hang guard (a FIFO that blocks), not a speed limit.
    p = subprocess.run(kcs_command(*args), cwd=cwd, stdout=stdout, stderr=subprocess.PIPE,
                       stdin=subprocess.DEVNULL, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def snapshot(d):
    """Every entry of @d: name -> (is link, link text or file bytes)."""
    out = {}
    for name in sorted(os.listdir(d)):
        p = os.path.join(d, name)
        if os.path.islink(p):
            out[name] = ("link", os.readlink(p))
        elif os.path.isfile(p):
            with open(p, "rb") as f:
                out[name] = ("file", f.read())
        else:
            out[name] = ("other", None)
    return out


# Extra arguments each -o command needs to produce an output.
COMMANDS = [("budget", []), ("trim", ["--speed", "20m/s", "--ay", "0.3"]),
            ("dynamics", ["--speeds", "10,20m/s"]), ("response", ["--speed", "20m/s"]), ("roll", []),
            ("sweep", []), ("steering", []), ("oncentre", []), ("sensitivity", []), ("check", [])]


def test_output_is_the_input():
    for cmd, extra in COMMANDS:
        with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
            shutil.copy(SEDAN, os.path.join(d, "in.yaml"))
            os.symlink("in.yaml", os.path.join(d, "alias.yaml"))
            os.link(os.path.join(d, "in.yaml"), os.path.join(d, "hard.yaml"))
            before = snapshot(d)
            spellings = ["in.yaml", "./in.yaml", os.path.join(d, "in.yaml"), "alias.yaml", "hard.yaml"]
            for out in spellings if cmd == "budget" else spellings[::3]:
                rc, so, se = run(cmd, "in.yaml", *extra, "-o", out, cwd=d)
                want = f"kcsteer {cmd}: refusing to write '{out}': it is the input design 'in.yaml'\n"
                check(f"{cmd} in.yaml -o {out}: refused, exit 4, both named",
                      rc == 4 and se == want and so == "", (rc, se))
            check(f"{cmd}: nothing created or changed by the refusals", snapshot(d) == before)
    # compare: any of its designs.
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        shutil.copy(SEDAN, os.path.join(d, "a.yaml"))
        shutil.copy(BUICK, os.path.join(d, "b.yaml"))
        before = snapshot(d)
        rc, so, se = run("compare", "a.yaml", "b.yaml", "-o", "b.yaml", cwd=d)
        check("compare a b -o b: refused", rc == 4 and se ==
              "kcsteer compare: refusing to write 'b.yaml': it is the input design 'b.yaml'\n", (rc, se))
        check("compare: nothing changed", snapshot(d) == before)


def spec_dir(d):
    """A copy of the sedan spec whose base design is the copy in.yaml beside it."""
    shutil.copy(SEDAN, os.path.join(d, "in.yaml"))
    with open(SPEC) as f:
        text = f.read()
    lines = [("design: in.yaml" if l.startswith("design:") else l) for l in text.split("\n")]
    with open(os.path.join(d, "spec.yaml"), "w") as f:
        f.write("\n".join(lines))


def test_spec_inputs():
    spec_msg = "refusing to write 'spec.yaml': it is the spec 'spec.yaml'\n"
    base_msg = "refusing to write 'in.yaml': it is the spec's base design 'in.yaml'\n"
    cases = [(("optimise", "spec.yaml", "-o", "spec.yaml"), "optimise", spec_msg),
             (("optimise", "spec.yaml", "-o", "in.yaml"), "optimise", base_msg),
             (("explore", "spec.yaml", "--samples", "4", "-o", "spec.yaml"), "explore", spec_msg),
             (("explore", "spec.yaml", "--samples", "4", "--summary", "in.yaml"), "explore", base_msg),
             (("sensitivity", "spec.yaml", "-o", "in.yaml"), "sensitivity", base_msg),
             (("sensitivity", "spec.yaml", "-o", "spec.yaml"), "sensitivity", spec_msg)]
    for args, cmd, msg in cases:
        with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
            spec_dir(d)
            before = snapshot(d)
            rc, so, se = run(*args, cwd=d)
            check(f"{' '.join(args)}: refused, exit 4", rc == 4 and se == f"kcsteer {cmd}: {msg}" and so == "",
                  (rc, se))
            check(f"{' '.join(args)}: nothing changed", snapshot(d) == before)


def test_refused_up_front():
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        spec_dir(d)
        before = snapshot(d)
        rc, so, se = run("optimise", "spec.yaml", "-o", "no-dir/opt.yaml", cwd=d)
        check("optimise -o into a missing directory: refused before the solve (no result printed)",
              rc == 4 and so == "" and se == "kcsteer optimise: cannot write 'no-dir/opt.yaml': "
              f"{os.strerror(2)}\n", (rc, se[-300:]))
        rc, so, se = run("explore", "spec.yaml", "--samples", "4", "-o", "out.csv", "--summary", "./out.csv", cwd=d)
        check("explore -o X --summary X: refused (the summary would replace the samples)",
              rc == 2 and so == "" and se == "kcsteer explore: -o and --summary name the same file "
              "('out.csv', './out.csv')\nTry 'kcsteer explore --help'.\n", (rc, se))
        check("refused up front: nothing created", snapshot(d) == before)


def test_check_output():
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        shutil.copy(SEDAN, os.path.join(d, "in.yaml"))
        rc, so, se = run("check", "in.yaml", "-o", "ok.txt", cwd=d)
        _, want, _ = run("check", "in.yaml", cwd=d)
        with open(os.path.join(d, "ok.txt")) as f:
            check("check -o FILE writes the file (it was ignored)", rc == 0 and so == "" and f.read() == want, (rc, se))
        with open(os.path.join(d, "bad.yaml"), "w") as f:
            f.write("name: x\n")
        rc, so, se = run("check", "bad.yaml", "-o", "bad.txt", cwd=d)
        check("check of an invalid design -o FILE (text): no file made", rc == 1 and not os.path.exists(os.path.join(d, "bad.txt")))


def test_symlinks():
    rc, expect, _ = run("budget", BUICK)
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        with open(os.path.join(d, "target.txt"), "w") as f:
            f.write("keep\n")
        os.symlink("target.txt", os.path.join(d, "link.txt"))
        rc, so, se = run("budget", BUICK, "-o", "link.txt", cwd=d)
        check("-o link: exit 0", rc == 0 and se == "" and so == "", (rc, se))
        check("-o link: the link is still a link to target.txt",
              os.path.islink(os.path.join(d, "link.txt")) and os.readlink(os.path.join(d, "link.txt")) == "target.txt")
        with open(os.path.join(d, "target.txt")) as f:
            check("-o link: the target holds the output", f.read() == expect)
        check("-o link: no other file", sorted(os.listdir(d)) == ["link.txt", "target.txt"], os.listdir(d))
        # A chain of links into another directory: the temporary goes beside the final target.
        os.mkdir(os.path.join(d, "sub"))
        os.symlink("../link.txt", os.path.join(d, "sub", "l2"))
        os.chmod(os.path.join(d, "target.txt"), 0o640)
        rc, so, se = run("budget", SEDAN, "-o", "sub/l2", cwd=d)
        _, sedan_out, _ = run("budget", SEDAN)
        with open(os.path.join(d, "target.txt")) as f:
            check("-o link chain: final target written, its mode kept",
                  rc == 0 and f.read() == sedan_out and os.stat(os.path.join(d, "target.txt")).st_mode & 0o777 == 0o640)
        check("-o link chain: both links kept", os.path.islink(os.path.join(d, "sub", "l2"))
              and os.path.islink(os.path.join(d, "link.txt")) and os.listdir(os.path.join(d, "sub")) == ["l2"])
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        os.symlink("missing.txt", os.path.join(d, "dangling"))
        rc, so, se = run("budget", BUICK, "-o", "dangling", cwd=d)
        check("-o dangling link: refused, exit 4", rc == 4 and se ==
              "kcsteer budget: refusing to write 'dangling': it is a symbolic link to 'missing.txt', "
              "which does not exist\n", (rc, se))
        check("-o dangling link: nothing created", os.listdir(d) == ["dangling"], os.listdir(d))
        os.mkdir(os.path.join(d, "dir"))
        os.symlink("dir", os.path.join(d, "dirlink"))
        for out in ("dirlink", "dir"):
            rc, so, se = run("budget", BUICK, "-o", out, cwd=d)
            check(f"-o {out} (a directory): refused, exit 4",
                  rc == 4 and se == f"kcsteer budget: cannot write '{out}': it is a directory\n", (rc, se))
        check("-o directory: nothing created", os.listdir(os.path.join(d, "dir")) == [])


def test_stdout_in_place():
    rc, expect, _ = run("budget", BUICK)
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        # A substitute for /dev/stdout: a link to /proc/self/fd/1 in a private directory.
        os.symlink("/proc/self/fd/1", os.path.join(d, "stdout"))
        cap = os.path.join(d, "captured.txt")
        with open(cap, "w") as f:
            rc, _, se = run("budget", BUICK, "-o", "stdout", cwd=d, stdout=f)
        with open(cap) as f:
            check("-o link to /proc/self/fd/1: the redirected file gets the output", rc == 0 and f.read() == expect, se)
        check("-o link to /proc/self/fd/1: still a link", os.path.islink(os.path.join(d, "stdout")))
        check("-o link to /proc/self/fd/1: nothing else created", sorted(os.listdir(d)) == ["captured.txt", "stdout"])
        # Standard output appended to the input design: the descriptor is the input file.
        shutil.copy(SEDAN, os.path.join(d, "in.yaml"))
        with open(os.path.join(d, "in.yaml"), "a") as f:
            rc, _, se = run("budget", "in.yaml", "-o", "stdout", cwd=d, stdout=f)
        with open(os.path.join(d, "in.yaml"), "rb") as f, open(SEDAN, "rb") as g:
            check("-o (a link to) /proc/self/fd/1 >> the input: refused, input unchanged",
                  rc == 4 and se == "kcsteer budget: refusing to write 'stdout': it is the input design 'in.yaml'\n"
                  and f.read() == g.read() and os.path.islink(os.path.join(d, "stdout")), (rc, se))
        # The real /dev/stdout, in a private mount namespace whose /dev is a scratch tmpfs, so
        # a kcsteer that renamed over it could only replace the scratch link.
        if shutil.which("unshare") and subprocess.run(["unshare", "-m", "true"], capture_output=True).returncode == 0:
            cap2 = os.path.join(d, "cap2.txt")
            script = ('mount -t tmpfs kcs-dev /dev && ln -s /proc/self/fd/1 /dev/stdout && '
                      '"$@" > "$KCS_CAP"; rc=$?; test -L /dev/stdout || rc=99; exit $rc')
            env = dict(os.environ, KCS_CAP=cap2)
            p = subprocess.run(["unshare", "-m", "--propagation", "private", "sh", "-c", script, "sh",
                                *kcs_command("budget", BUICK, "-o", "/dev/stdout")],
                               capture_output=True, text=True, env=env, timeout=60)
            with open(cap2) as f:
                check("-o /dev/stdout > file: the file gets the output, /dev/stdout stays a link",
                      p.returncode == 0 and f.read() == expect, (p.returncode, p.stderr))
        else:
            check("# SKIP -o /dev/stdout in a private mount: unshare -m not permitted", True)
        check("the machine's /dev/stdout is still a symbolic link", os.path.islink("/dev/stdout"))
    # Pipes: /dev/stdout and /dev/fd/1 write to the pipe.
    for out in ("/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"):
        rc, so, se = run("budget", BUICK, "-o", out)
        check(f"-o {out} into a pipe", rc == 0 and so == expect, (rc, se))


def test_full_device():
    for args in (("--help",), ("--version",), ("help",), ("budget", "--help"), ("help", "budget"),
                 ("budget", BUICK)):
        with open("/dev/full", "w") as full:
            rc, _, se = run(*args, stdout=full)
        cmd = "kcsteer budget" if "budget" in args else "kcsteer"
        check(f"kcsteer {' '.join(args)} > /dev/full: exit 4",
              rc == 4 and se == f"{cmd}: cannot write standard output: {ENOSPC}\n", (rc, se))
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        spec_dir(d)
        before = snapshot(d)
        rc, so, se = run("optimise", "spec.yaml", "-o", "/dev/full", cwd=d)
        check("optimise -o /dev/full: exit 4, no abort",
              rc == 4 and se.endswith(f"kcsteer optimise: cannot write '/dev/full': {ENOSPC}\n"), (rc, se[-300:]))
        check("optimise -o /dev/full: nothing left behind", snapshot(d) == before)
        rc, so, se = run("budget", "in.yaml", "-o", "/dev/full", cwd=d)
        check("budget -o /dev/full: exit 4",
              rc == 4 and se == f"kcsteer budget: cannot write '/dev/full': {ENOSPC}\n", (rc, se))


def test_long_names():
    rc, expect, _ = run("budget", BUICK)
    for n in (245, 250, 255):
        with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
            name = "n" * n
            rc, so, se = run("budget", BUICK, "-o", name, cwd=d)
            ok = rc == 0 and os.listdir(d) == [name]
            if ok:
                with open(os.path.join(d, name)) as f:
                    ok = f.read() == expect
            check(f"-o a {n}-byte name: written, nothing else left", ok, (rc, se))
            # optimise's design writer too.
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        spec_dir(d)
        name = "d" * 255
        rc, so, se = run("optimise", "spec.yaml", "-o", name, cwd=d)
        check("optimise -o a 255-byte name: the design is written and loads",
              rc == 0 and os.path.isfile(os.path.join(d, name)) and run("check", name, cwd=d)[0] == 0, (rc, se[-300:]))
        check("optimise -o a 255-byte name: no temporary left", sorted(os.listdir(d)) == sorted(["in.yaml", "spec.yaml", name]))


def test_fifo_input():
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        os.mkfifo(os.path.join(d, "fifo.yaml"))
        rc, so, se = run("budget", "fifo.yaml", cwd=d)
        check("a FIFO design: refused at once, exit 1",
              rc == 1 and se == "fifo.yaml: error: cannot open: not a regular file (a FIFO)\n", (rc, se))
        rc, so, se = run("compare", SEDAN, "fifo.yaml", cwd=d)
        check("compare with a FIFO design: refused, exit 1",
              rc == 1 and se == "fifo.yaml: error: cannot open: not a regular file (a FIFO)\n", (rc, se))
        rc, so, se = run("budget", ".", cwd=d)
        check("a directory as design: refused, exit 1",
              rc == 1 and se == ".: error: cannot open: not a regular file (a directory)\n", (rc, se))
        with open(SPEC) as f:
            lines = f.read().split("\n")
        row = next(i for i, l in enumerate(lines, 1) if l.startswith("design:"))
        lines[row - 1] = "design: fifo.yaml"
        with open(os.path.join(d, "spec.yaml"), "w") as f:
            f.write("\n".join(lines))
        # "design: " is 8 characters: the value starts in column 9.
        want = f"spec.yaml:{row}:9: error: base design 'fifo.yaml': cannot open: not a regular file (a FIFO)\n"
        for cmd in ("check-spec", "optimise", "explore", "sensitivity"):
            rc, so, se = run(cmd, "spec.yaml", cwd=d)
            check(f"{cmd}: a spec whose design: is a FIFO is refused at once, exit 1", rc == 1 and se == want, (rc, se))
    # The explore partial-output probe must not open a FIFO output for reading either: a
    # FIFO output is written in place, to its reader.
    with tempfile.TemporaryDirectory(prefix="kcs-out-") as d:
        fifo = os.path.join(d, "out.fifo")
        os.mkfifo(fifo)
        reader = subprocess.Popen(["cat", fifo], stdout=subprocess.PIPE)
        rc, so, se = run("explore", SPEC, "--samples", "4", "--format", "csv", "-o", fifo)
        got = reader.communicate(timeout=60)[0].decode()
        check("explore -o FIFO: written in place to its reader", rc == 0 and got.startswith("sample,"), (rc, se))


tap.run_tests(test_output_is_the_input, test_spec_inputs, test_refused_up_front, test_check_output, test_symlinks, test_stdout_in_place, test_full_device,
              test_long_names, test_fifo_input)

tap.emit(max_lines=10)

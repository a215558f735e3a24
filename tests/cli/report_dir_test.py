#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# kcsteer report never destroys what it did not write: the manifest (.kcsteer-report) and
# the refusals (a foreign entry, an input inside the destination, a dangling link), -o
# through a symbolic link, the temporaries of killed runs, and names from a design escaped
# in report.md and index.html. Every expected message is written out here by hand.
# usage: report_dir_test.py KCSTEER SOURCE_ROOT       (TAP output)
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import tap
from tap import check

KCS, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
BUICK = os.path.join(ROOT, "designs", "buick-1949.yaml")
SEDAN = os.path.join(ROOT, "designs", "sedan.yaml")


def run(*args, cwd):
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [KCS, *args]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def tree(path):
    """Every entry under path, relative, directories with a trailing slash."""
    out = []
    for top, dirs, files in os.walk(path):
        rel = os.path.relpath(top, path)
        for d in dirs:
            out.append(os.path.normpath(os.path.join(rel, d)) + "/")
        for f in files:
            out.append(os.path.normpath(os.path.join(rel, f)))
    return sorted(out)


def report(tmp, name, design=BUICK):
    rc, _, err = run("report", design, "-o", name, cwd=tmp)
    check(f"{name}: a report is written", rc == 0, err)
    return os.path.join(tmp, name)


def refused(tmp, what, args, message, untouched):
    """The command exits 4 with exactly @message and leaves @untouched as it was."""
    before = {p: (tree(p), open(os.path.join(p, "index.html")).read()
                  if os.path.exists(os.path.join(p, "index.html")) else None) for p in untouched}
    rc, _, err = run("report", *args, cwd=tmp)
    check(f"{what}: exit 4", rc == 4, (rc, err))
    check(f"{what}: the message", err == message + "\n", err)
    for p in untouched:
        after = (tree(p), open(os.path.join(p, "index.html")).read()
                 if os.path.exists(os.path.join(p, "index.html")) else None)
        check(f"{what}: {os.path.basename(p)} untouched", after == before[p])
    check(f"{what}: no temporary left", not [f for f in os.listdir(tmp) if ".tmp" in f],
          os.listdir(tmp))


def project_version():
    m = re.search(r"version\s*:\s*'([^']+)'", open(os.path.join(ROOT, "meson.build")).read())
    return m.group(1)


def test_manifest(tmp):
    r = report(tmp, "man")
    lines = open(os.path.join(r, ".kcsteer-report")).read().splitlines()
    body = [l for l in lines if l and not l.startswith("#")]
    check("manifest: format line", body[:1] == ["kcsteer report manifest 1"], body[:2])
    check("manifest: the version that wrote it", body[1:2] == [f"kcsteer {project_version()}"],
          body[:2])
    listed = sorted(l[4:] + "/" if l.startswith("dir ") else l[5:] for l in body[2:])
    real = [e for e in tree(r) if e != ".kcsteer-report"]
    check("manifest: lists exactly what is in the report", listed == real,
          sorted(set(listed) ^ set(real)))
    check("manifest: the report's own files are listed",
          {"index.html", "report.md", "plots/", "data/", "plots/budget.svg",
           "data/budget.csv", "data/budget.json"} <= set(listed))


def test_foreign(tmp):
    r = report(tmp, "R")
    open(os.path.join(r, "notes.txt"), "w").write("mine")
    refused(tmp, "a report holding a user's file", [SEDAN, "-o", "R"],
            "kcsteer report: 'R' holds 'R/notes.txt', which kcsteer did not write; not replacing it",
            [r])
    os.remove(os.path.join(r, "notes.txt"))
    os.mkdir(os.path.join(r, "plots", "mine"))
    open(os.path.join(r, "plots", "mine", "a.txt"), "w").write("mine")
    refused(tmp, "a user's folder inside plots/", [SEDAN, "-o", "R/"],
            "kcsteer report: 'R' holds 'R/plots/mine', which kcsteer did not write; not replacing it",
            [r])
    shutil.rmtree(os.path.join(r, "plots", "mine"))
    os.symlink("/", os.path.join(r, "data", "root"))
    refused(tmp, "a symbolic link inside a report", [SEDAN, "-o", "R"],
            "kcsteer report: 'R' holds 'R/data/root', which kcsteer did not write; not replacing it",
            [r])
    check("... the link is kept", os.path.islink(os.path.join(r, "data", "root")))
    os.remove(os.path.join(r, "data", "root"))
    # A listed file replaced by a directory of the same name is not what kcsteer wrote.
    os.remove(os.path.join(r, "report.md"))
    os.mkdir(os.path.join(r, "report.md"))
    refused(tmp, "a listed file that is now a directory", [SEDAN, "-o", "R"],
            "kcsteer report: 'R' holds 'R/report.md', which kcsteer did not write; not replacing it",
            [r])
    os.rmdir(os.path.join(r, "report.md"))
    rc, _, err = run("report", SEDAN, "-o", "R", cwd=tmp)
    check("with only its own files left it is replaced", rc == 0 and
          "sedan" in open(os.path.join(r, "index.html")).read().lower(), err)
    # The case: a directory with a user's file and subfolder and an empty marker.
    u = os.path.join(tmp, "U")
    os.makedirs(os.path.join(u, "sub"))
    open(os.path.join(u, ".kcsteer-report"), "w").close()
    open(os.path.join(u, "thesis.tex"), "w").write("mine")
    open(os.path.join(u, "sub", "data.csv"), "w").write("1,2\n")
    refused(tmp, "user files and an empty marker", [SEDAN, "-o", "U"],
            "kcsteer report: 'U' holds 'U/sub', which kcsteer did not write; not replacing it", [u])
    check("... every user file kept", tree(u) == [".kcsteer-report", "sub/", "sub/data.csv",
                                                   "thesis.tex"], tree(u))
    d = os.path.join(tmp, "damaged")
    shutil.copytree(r, d)
    open(os.path.join(d, ".kcsteer-report"), "w").write("kcsteer report manifest 1\nkcsteer 0.1.0\n"
                                                         "file index.html\nrm -rf /\n")
    refused(tmp, "a damaged manifest", [SEDAN, "-o", "damaged"],
            "kcsteer report: 'damaged' has a damaged manifest (.kcsteer-report line 4); "
            "not replacing it", [d])


def test_legacy(tmp):
    """Reports of kcsteer 0.1.0 carry a one-line marker: replaced when shaped as a report."""
    old = os.path.join(tmp, "old")
    shutil.copytree(os.path.join(ROOT, "reports", "sedan"), old)
    # The kept example as kcsteer 0.1.0 marked it (the examples now carry a manifest).
    open(os.path.join(old, ".kcsteer-report"), "w").write(
        "This directory is a kcsteer report; kcsteer report may replace it.\n")
    check("legacy: the example is shaped as a report", os.path.isfile(os.path.join(old, "report.md")))
    junk = os.path.join(tmp, "old-junk")
    shutil.copytree(old, junk)
    open(os.path.join(junk, "data", "mine.csv"), "w").write("1\n")  # not linked by report.md
    refused(tmp, "legacy: a data file its report.md does not link", [SEDAN, "-o", "old-junk"],
            "kcsteer report: 'old-junk' holds 'old-junk/data/mine.csv', which kcsteer did not "
            "write; not replacing it", [junk])
    rc, _, err = run("report", BUICK, "-o", "old", cwd=tmp)
    check("legacy: a 0.1.0 report is replaced", rc == 0 and
          "Buick" in open(os.path.join(old, "index.html")).read(), err)
    check("legacy: ... and now carries a manifest",
          open(os.path.join(old, ".kcsteer-report")).read().count("\nkcsteer report manifest 1\n") == 1)


def test_inputs(tmp):
    r = report(tmp, "In")
    shutil.copy(BUICK, os.path.join(r, "mydesign.yaml"))
    refused(tmp, "the design inside the destination", ["In/mydesign.yaml", "-o", "In"],
            "kcsteer report: refusing to write 'In': it contains the input design "
            "'In/mydesign.yaml'", [r])
    check("... the design is kept", open(os.path.join(r, "mydesign.yaml")).read() ==
          open(BUICK).read())
    refused(tmp, "a compared design inside the destination",
            [SEDAN, "--compare", os.path.join(r, "mydesign.yaml"), "-o", "In"],
            "kcsteer report: refusing to write 'In': it contains the input design "
            f"'{os.path.join(r, 'mydesign.yaml')}'", [r])
    # The same directory named through a symbolic link.
    os.symlink("In", os.path.join(tmp, "InLink"))
    refused(tmp, "the design inside the destination, through a link",
            ["In/mydesign.yaml", "-o", "InLink"],
            "kcsteer report: refusing to write 'InLink': it contains the input design "
            "'In/mydesign.yaml'", [r])
    # A spec inside it, and a spec whose base design is inside it.
    spec = open(os.path.join(ROOT, "specs", "sedan-targets.yaml")).read()
    spec_out = spec.replace("design: ../designs/sedan.yaml", f"design: {SEDAN}")
    open(os.path.join(r, "spec.yaml"), "w").write(spec_out)
    refused(tmp, "the spec inside the destination", ["In/spec.yaml", "-o", "In"],
            "kcsteer report: refusing to write 'In': it contains the spec 'In/spec.yaml'", [r])
    os.remove(os.path.join(r, "spec.yaml"))
    shutil.copy(SEDAN, os.path.join(r, "base.yaml"))
    open(os.path.join(tmp, "spec.yaml"), "w").write(
        spec.replace("design: ../designs/sedan.yaml", "design: In/base.yaml"))
    refused(tmp, "the spec's base design inside the destination", ["spec.yaml", "-o", "In"],
            "kcsteer report: refusing to write 'In': it contains the spec's base design "
            "'In/base.yaml'", [r])


def test_symlinks(tmp):
    target = report(tmp, "Target")
    os.symlink("Target", os.path.join(tmp, "Link"))
    rc, _, err = run("report", SEDAN, "-o", "Link", cwd=tmp)
    check("-o at a link to a report: written", rc == 0, err)
    check("... the link is still a link to it", os.readlink(os.path.join(tmp, "Link")) == "Target")
    check("... the report it points to is the new one",
          "sedan" in open(os.path.join(target, "index.html")).read().lower() and
          "Buick" not in open(os.path.join(target, "report.md")).read().splitlines()[0])
    check("... no temporary left", not [f for f in os.listdir(tmp) if ".tmp" in f], os.listdir(tmp))
    # A chain of links, one of them relative to another directory.
    os.mkdir(os.path.join(tmp, "sub"))
    os.symlink("../Link", os.path.join(tmp, "sub", "Hop"))
    os.symlink("sub/Hop", os.path.join(tmp, "Chain"))
    rc, _, err = run("report", BUICK, "-o", "Chain", cwd=tmp)
    check("-o at a chain of links: written where it ends", rc == 0 and
          "Buick" in open(os.path.join(target, "report.md")).read().splitlines()[0], err)
    check("... every link kept", [os.readlink(os.path.join(tmp, p)) for p in
                                  ("Chain", "sub/Hop", "Link")] == ["sub/Hop", "../Link", "Target"])
    check("... no temporary left", not [f for f in os.listdir(tmp) if ".tmp" in f] and
          os.listdir(os.path.join(tmp, "sub")) == ["Hop"])
    os.mkdir(os.path.join(tmp, "photos"))
    open(os.path.join(tmp, "photos", "a.jpg"), "w").write("x")
    os.symlink("photos", os.path.join(tmp, "ToPhotos"))
    rc, _, err = run("report", BUICK, "-o", "ToPhotos", cwd=tmp)
    check("-o at a link to a directory that is not a report: exit 4, named as given",
          rc == 4 and err == "kcsteer report: 'ToPhotos' exists and is not a kcsteer report (no "
          ".kcsteer-report); not replacing it\n", (rc, err))
    check("... the directory untouched", os.listdir(os.path.join(tmp, "photos")) == ["a.jpg"])
    os.symlink("nowhere", os.path.join(tmp, "Dangling"))
    rc, _, err = run("report", SEDAN, "-o", "Dangling", cwd=tmp)
    check("-o at a dangling link: exit 4", rc == 4, (rc, err))
    check("... the message", err == "kcsteer report: refusing to write 'Dangling': it is a symbolic link to "
          "'nowhere', which does not exist\n", err)
    check("... nothing made through it", os.path.islink(os.path.join(tmp, "Dangling")) and
          not os.path.exists(os.path.join(tmp, "nowhere")))


def test_long_name(tmp):
    """A 255-byte DIR name (the file-name limit): the temporary beside it must fit too."""
    name = "r" * 255
    for what in ("written", "replaced"):
        rc, _, err = run("report", BUICK, "-o", name, cwd=tmp)
        check(f"a 255-character -o name: {what}", rc == 0 and
              os.path.exists(os.path.join(tmp, name, "index.html")), (rc, err[:300]))
    check("a 255-character -o name: no temporary left", os.listdir(tmp) == [name],
          [f[:40] for f in os.listdir(tmp)])


def dead_pid():
    p = subprocess.Popen(["true"])
    p.wait()
    return p.pid  # reaped: no such process any more (reuse within this test is negligible)


def test_stale(tmp):
    report(tmp, "S")
    dead, live = dead_pid(), os.getpid()
    def temp(pid, tag, user_file=False):
        t = os.path.join(tmp, f".S.tmp.{pid}.{tag}")
        os.makedirs(os.path.join(t, "plots"))
        os.makedirs(os.path.join(t, "data"))
        open(os.path.join(t, "index.html"), "w").write("<!DOCTYPE html>")
        open(os.path.join(t, "plots", "budget.svg"), "w").write("<svg/>")
        if user_file:
            open(os.path.join(t, "notes.txt"), "w").write("mine")
        return t
    stale, alive, mixed = temp(dead, "aB3xYz"), temp(live, "Q1w2E3"), temp(dead, "mixed1", True)
    other = os.path.join(tmp, f".Sx.tmp.{dead}.abcdef")  # another report's
    os.mkdir(other)
    rc, _, err = run("report", SEDAN, "-o", "S", cwd=tmp)
    check("stale temporaries: the report is written", rc == 0, err)
    check("the temporary of a dead run is removed", not os.path.exists(stale), os.listdir(tmp))
    check("the temporary of a live run is kept", tree(alive) == ["data/", "index.html", "plots/",
                                                                 "plots/budget.svg"], tree(alive))
    check("a dead run's temporary holding a user's file keeps that file",
          tree(mixed) == ["notes.txt"], tree(mixed))
    check("another report's temporary is not touched", os.path.isdir(other))
    for t in (alive, mixed, other):
        shutil.rmtree(t)


def start_spec_report(out, samples):
    """A spec report to @out; returns the process once it is working on the samples."""
    cmd = shlex.split(os.environ.get("KCS_WRAP", "")) + [
        KCS, "report", "specs/sedan-targets.yaml", "--samples", str(samples), "--progress",
        "-o", out]
    p = subprocess.Popen(cmd, cwd=ROOT, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL,
                         text=True)
    for line in p.stderr:
        if line.startswith("kcsteer report: design space: "):
            break
    return p


def test_killed(tmp):
    """The issue's case: a report killed outright leaves its temporary; the next run removes it."""
    out = os.path.join(tmp, "K")
    p = start_spec_report(out, 1000000)
    left = [f for f in os.listdir(tmp) if f.startswith(f".K.tmp.{p.pid}.")]
    p.kill()
    p.communicate(timeout=120)
    check("SIGKILL: the run leaves .K.tmp.PID.XXXXXX", len(left) == 1 and
          os.path.isdir(os.path.join(tmp, left[0])), os.listdir(tmp))
    check("... with the pid in its name", re.fullmatch(rf"\.K\.tmp\.{p.pid}\.[A-Za-z0-9]{{6}}",
                                                        left[0] if left else ""), left)
    rc, _, err = run("report", BUICK, "-o", "K", cwd=tmp)
    check("the next run writes the report", rc == 0, err)
    check("... and removes the dead run's temporary", os.listdir(tmp) == ["K"], os.listdir(tmp))


def test_late_file(tmp):
    """A file put into the old report while the new one is made: refused at the end, kept."""
    r = report(tmp, "Late")
    before = open(os.path.join(r, "index.html")).read()
    p = start_spec_report(r, 20000)
    open(os.path.join(r, "late.txt"), "w").write("mine")
    _, err = p.communicate(timeout=300)
    check("a file added during the run: exit 4", p.returncode == 4, (p.returncode, err[-300:]))
    check("... the message", err.endswith(f"kcsteer report: '{r}' holds '{r}/late.txt', which "
                                          "kcsteer did not write; not replacing it\n"), err[-300:])
    check("... the file and the old report kept", open(os.path.join(r, "late.txt")).read() ==
          "mine" and open(os.path.join(r, "index.html")).read() == before)
    check("... no temporary left", os.listdir(tmp) == ["Late"], os.listdir(tmp))


def test_names(tmp):
    """A design's name is text in both documents: no HTML, link or reference gets through."""
    name = "<script>alert(1)</script> & [x](javascript:alert(2)) &lt;b&gt; a` <img src=x> `b"
    text = open(BUICK).read()
    hostile = re.sub(r"(?m)^name: .*$", "name: '" + name + "'", text)
    check("names: the design was rewritten", hostile != text)
    open(os.path.join(tmp, "hostile.yaml"), "w").write(hostile)
    rc, _, err = run("report", "hostile.yaml", "-o", "H", cwd=tmp)
    check("names: written", rc == 0, err)
    md = open(os.path.join(tmp, "H", "report.md")).read()
    page = open(os.path.join(tmp, "H", "index.html")).read()
    md_name = (r"\<script>alert(1)\</script> & \[x\](javascript:alert(2)) \&lt;b\&gt; "
               "a` <img src=x> `b")
    check("names: report.md title escaped", md.splitlines()[0] == "# kcsteer report: " + md_name,
          md.splitlines()[0])
    # In the summary the name sits in a code span, literal in Markdown, until its own
    # backquote ends the span: what follows is text again and escaped.
    md_code = ("<script>alert(1)</script> & [x](javascript:alert(2)) &lt;b&gt; "
               r"a` \<img src=x> `b")
    check("names: report.md summary escaped", "Design `" + md_code + "` from `hostile.yaml`." in md)
    rest = md.replace(md_name, "").replace(md_code, "")  # where it is checked above
    check("names: no raw tag or link elsewhere in report.md",
          not re.search(r"<(script|/script|img)", rest) and "](javascript" not in rest)
    html_name = ("&lt;script&gt;alert(1)&lt;/script&gt; &amp; [x](javascript:alert(2)) "
                 "&amp;lt;b&amp;gt; a")
    check("names: index.html <title> escaped",
          "<title>kcsteer report: " + html_name + "` &lt;img src=x&gt; `b</title>" in page)
    check("names: index.html heading escaped",
          "<h1>kcsteer report: " + html_name + "<code> &lt;img src=x&gt; </code>b</h1>" in page)
    check("names: no raw tag in index.html", "<script" not in page and "<img" not in page)
    # A spec's name, and file names heading the columns of --compare.
    spec = open(os.path.join(ROOT, "specs", "sedan-targets.yaml")).read()
    spec = re.sub(r"(?m)^name: .*$", "name: '<img src=x onerror=alert(1)>'", spec)
    spec = spec.replace("design: ../designs/sedan.yaml", f"design: {SEDAN}")
    open(os.path.join(tmp, "spec.yaml"), "w").write(spec)
    rc, _, err = run("report", "spec.yaml", "--explore", "none", "-o", "SP", cwd=tmp)
    check("names: spec report written", rc in (0, 3), err)
    md = open(os.path.join(tmp, "SP", "report.md")).read()
    page = open(os.path.join(tmp, "SP", "index.html")).read()
    check("names: a spec's name escaped in report.md",
          md.splitlines()[0] == r"# kcsteer report: \<img src=x onerror=alert(1)>", md.splitlines()[0])
    check("names: a spec's name escaped in index.html",
          "<h1>kcsteer report: &lt;img src=x onerror=alert(1)&gt;</h1>" in page and "<img" not in page)
    shutil.copy(SEDAN, os.path.join(tmp, "<b>x.yaml"))
    rc, _, err = run("report", BUICK, "--compare", "<b>x.yaml", "-o", "CMP", cwd=tmp)
    check("names: compare report written", rc == 0, err)
    md = open(os.path.join(tmp, "CMP", "report.md")).read()
    page = open(os.path.join(tmp, "CMP", "index.html")).read()
    head = [l for l in md.splitlines() if l.startswith("| row or metric")]
    check("names: a compared file's name escaped in report.md tables", head == [
        r"| row or metric | unit | buick-1949 | \<b>x | \<b>x - buick-1949 |"], head)
    # The command line quoted in a code span is literal Markdown; nowhere else is it raw.
    rest = [l for l in md.splitlines() if "<b>" in l.replace(r"\<b>", "")]
    check("names: ... and nowhere raw but in the quoted command", len(rest) == 1 and
          rest[0].startswith("Made by `kcsteer report ") and "--compare <b>x.yaml`" in rest[0], rest)
    check("names: ... and in index.html", "<th>&lt;b&gt;x</th>" in page and "<b>" not in page)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for t in (test_manifest, test_foreign, test_legacy, test_inputs, test_symlinks,
                  test_long_name, test_stale, test_killed, test_late_file,
                  test_names):
            d = os.path.join(tmp, t.__name__)
            os.mkdir(d)
            try:
                t(d)
            except OSError as e:  # what an earlier step should have kept is gone
                check(f"{t.__name__}: ran to the end", False, repr(e))
    return 1 if tap.emit() else 0


sys.exit(main())

"""Files the tests in tests/cli write and read: inputs written into a temporary folder, the
text of an output that may be missing, the rows of a Markdown table in a report.

    from fixtures import write, read_text, md_table
    spec = write(d, "s.yaml", "design: ...")     # the path written
    rows = md_table(read_text(md), "metric")     # [] when the file or the table is absent
    check_report_rows("the table", run, d, design, free, {target: its row, ...})
"""
import os

from tap import check


def write(d, name, text):
    """Write @p text to @p d / @p name; the path."""
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def read_text(path):
    """The text of the file at @p path, or "" when there is none (an output not written)."""
    if not os.path.isfile(path):
        return ""
    with open(path) as f:
        return f.read()


def md_table(md, header):
    """Rows (lists of cells) of the first Markdown table whose header starts with @p header
    (the cells as written, "metric | target | P(met)")."""
    lines = md.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("| " + header + " |"):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip("|").split(" | ")])
            return rows
    return []


def report_md(run, spec, out_dir):
    """`kcsteer report SPEC -o OUT_DIR` through the test's @p run: (exit status, stderr, the
    text of OUT_DIR/report.md or "")."""
    rc, _, err = run("report", spec, "-o", out_dir)
    return rc, err, read_text(os.path.join(out_dir, "report.md"))


# The head of report.md's targets table.
TARGETS_HEADER = "| metric | at (ay, speed, frequency) | target |"


def check_report_rows(name, run, d, design, free, rows):
    """Write D/rep.yaml (@p design, the one free-parameter line @p free, the keys of @p rows as
    its target mappings), `kcsteer report` it into D/rep and check, as the point @p name, that
    the report was written (exit 0) with TARGETS_HEADER and each target's row, the values
    of @p rows; the detail shows the status, stderr and the table's lines."""
    p = write(d, "rep.yaml", "design: %s\nfree:\n  %s\ntargets:\n%s"
              % (design, free, "".join("  - %s\n" % t for t in rows)))
    rc, err, text = report_md(run, p, os.path.join(d, "rep"))
    ok = rc == 0 and TARGETS_HEADER in text and all(r in text for r in rows.values())
    return check(name, ok, (rc, err, [l for l in text.splitlines() if l.startswith("| `")]))

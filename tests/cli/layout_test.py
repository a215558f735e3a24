#!/usr/bin/env python3
"""The source layout of docs/architecture.md, checked from the #include lines under src/.

Layers, lowest first: base < design < model < steady < study < report < cli. A public
header's layer is the highest layer whose .c files define its KCS_API functions (the
umbrella kcsteer.h: the highest of those it includes). Fails when
  - a *_priv.h is included from another folder;
  - a folder includes another folder's header that is not its interface (<layer>.h);
  - a lower layer includes a higher layer's header (quoted or <kcsteer/...>), or a public
    header includes a higher layer's public header;
  - src/cli includes anything of src/ outside src/cli (it uses include/kcsteer/ only);
  - a quoted include does not resolve beside the including file (the build gives each
    folder include/ and its own folder only);
  - the functions of one public header are defined in two layers;
  - two modules include each other, directly or round a longer cycle: a module is a
    public header, with the .c files that define its functions and the headers it includes.
The checker runs on the tree, then on temporary copies with one planted violation each:
each must be reported with its exact message.

Usage: layout_test.py SOURCE_ROOT
"""
import os
import re
import shutil
import sys
import tempfile

LAYERS = ["base", "design", "model", "steady", "study", "report", "cli"]
RANK = {name: i for i, name in enumerate(LAYERS)}

# Known violations still to be removed, each with its reason. An entry that no longer
# occurs fails the test too, so this list cannot go stale.
KNOWN = set()

# A layer's interfaces for the layers above: <layer>.h, and a few named here with the reason.
INTERFACES = {
    # The YAML front end of the two loaders (designs, specs) has its own header so that
    # <yaml.h> reaches only them, not every file that includes base.h.
    "base": {"base.h", "yaml_doc.h"},
}

INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*([<"])([^>"]+)[>"]', re.M)
API_DECL = re.compile(r"\bKCS_API\b[^;(]*?\b(\w+)\s*\(", re.S)
# A definition in the house style: return type and name from column 0, the body's brace
# after the parameter list (possibly on the next line).
DEFINITION = re.compile(r"^(?!static\b)[A-Za-z_][\w \t\*]*?\b(\w+)\(([^;{}]*?)\)\s*\{", re.M)


def strip_comments(code):
    pat = re.compile(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\\n])*"', re.S)
    return pat.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)) if not m.group(0).startswith('"')
                   else m.group(0), code)


def sources(root):
    """Every .c/.h under src/, as paths relative to @p root."""
    out = []
    for dirpath, _, files in os.walk(os.path.join(root, "src")):
        for f in files:
            if f.endswith((".c", ".h")):
                out.append(os.path.relpath(os.path.join(dirpath, f), root))
    return sorted(out)


def includes(root, rel):
    code = strip_comments(open(os.path.join(root, rel), encoding="utf-8").read())
    return [(code.count("\n", 0, m.start()) + 1, m.group(1), m.group(2))
            for m in INCLUDE.finditer(code)]


def folder(rel):
    """The layer folder of src/LAYER/file, or None."""
    parts = rel.split(os.sep)
    return parts[1] if len(parts) == 3 and parts[0] == "src" and parts[1] in RANK else None


def public_headers(root):
    d = os.path.join(root, "include", "kcsteer")
    return sorted(f for f in os.listdir(d) if f.endswith(".h"))


def analyse(root):
    """The list of violations of the tree at @p root (messages, sorted)."""
    bad = []
    files = sources(root)
    inc_of = {rel: includes(root, rel) for rel in files}

    # Where each function is defined, by layer.
    defined_in = {}
    for rel in files:
        if rel.endswith(".c") and folder(rel):
            code = strip_comments(open(os.path.join(root, rel), encoding="utf-8").read())
            for m in DEFINITION.finditer(code):
                defined_in.setdefault(m.group(1), set()).add(rel)

    # The layer of each public header, and the modules' .c files.
    pub = public_headers(root)
    pub_inc = {}
    layer_of = {}
    impl = {h: set() for h in pub}
    for h in pub:
        path = os.path.join(root, "include", "kcsteer", h)
        code = strip_comments(open(path, encoding="utf-8").read())
        pub_inc[h] = [(code.count("\n", 0, m.start()) + 1, m.group(2))
                      for m in INCLUDE.finditer(code) if m.group(1) == '"']
        layers = set()
        for name in API_DECL.findall(code):
            for rel in defined_in.get(name, ()):
                impl[h].add(rel)
                layers.add(folder(rel))
        if len(layers) > 1:
            bad.append("include/kcsteer/%s: its functions are defined in %s" %
                       (h, " and ".join("src/%s/" % l for l in sorted(layers, key=RANK.get))))
        layer_of[h] = max(layers, key=RANK.get) if layers else "base"
    # Headers that declare no function (kcsteer.h, common.h): the highest they include.
    for _ in pub:
        for h in pub:
            for _, n in pub_inc[h]:
                if n in layer_of and not impl[h] and RANK[layer_of[n]] > RANK[layer_of[h]]:
                    layer_of[h] = layer_of[n]
    for h in pub:
        if h == "kcsteer.h":
            continue
        for line, n in pub_inc[h]:
            if n in layer_of and RANK[layer_of[n]] > RANK[layer_of[h]]:
                bad.append("include/kcsteer/%s:%d: a %s-layer header includes %s of the %s layer"
                           % (h, line, layer_of[h], n, layer_of[n]))

    for rel in files:
        me = folder(rel)
        if me is None:
            bad.append("%s: not in a layer folder (%s)" % (rel, ", ".join(LAYERS)))
            continue
        for line, kind, name in inc_of[rel]:
            where = "%s:%d" % (rel, line)
            if kind == "<":
                if not name.startswith("kcsteer/"):
                    continue
                h = name[len("kcsteer/"):]
                if h not in layer_of:
                    bad.append("%s: includes %s, not a public header" % (where, name))
                elif me != "cli" and RANK[layer_of[h]] > RANK[me]:
                    bad.append("%s: the %s layer includes %s of the %s layer"
                               % (where, me, name, layer_of[h]))
                continue
            target = os.path.normpath(os.path.join(os.path.dirname(rel), name))
            if not os.path.isfile(os.path.join(root, target)):
                bad.append("%s: \"%s\" is not beside the file (each folder sees include/ "
                           "and its own folder only)" % (where, name))
                continue
            other = folder(target)
            if other == me:
                continue
            if me == "cli" or other == "cli" or other is None:
                bad.append("%s: includes %s: src/cli and the library meet only in "
                           "include/kcsteer/" % (where, target))
            elif target.endswith("_priv.h"):
                bad.append("%s: includes %s, a private header of src/%s/" % (where, target, other))
            elif os.path.basename(target) not in INTERFACES.get(other, {other + ".h"}):
                bad.append("%s: includes %s; src/%s/ is reached through %s.h only"
                           % (where, target, other, other))
            elif RANK[other] > RANK[me]:
                bad.append("%s: the %s layer includes %s of the %s layer"
                           % (where, me, target, other))

    # Module cycles over the public headers.
    edges = {h: set() for h in pub if h != "kcsteer.h"}
    for h in edges:
        for _, n in pub_inc[h]:
            if n in edges and n != h:
                edges[h].add(n)
        for rel in impl[h]:
            for _, kind, name in inc_of[rel]:
                n = name[len("kcsteer/"):] if kind == "<" and name.startswith("kcsteer/") else None
                if n in edges and n != h:
                    edges[h].add(n)
    bad += ["include cycle: " + " -> ".join(c) for c in cycles(edges)]
    return sorted(set(bad))


def cycles(edges):
    """One shortest cycle through each group of modules that include each other (a
    strongly connected component), from the group's first name."""
    index, low, stack, on, groups = {}, {}, [], set(), []

    def connect(v):  # Tarjan's algorithm
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                groups.append(sorted(group))

    for v in sorted(edges):
        if v not in index:
            connect(v)
    out = []
    for group in sorted(groups):
        start, members = group[0], set(group)
        prev, queue = {start: None}, [start]
        while queue:  # breadth-first inside the group, back to start
            u = queue.pop(0)
            if start in edges[u] and (u != start or len(group) == 1):
                path = [u]
                while prev[path[-1]] is not None:
                    path.append(prev[path[-1]])
                out.append(list(reversed(path)) + [start])
                break
            for w in sorted(edges[u] & members):
                if w not in prev:
                    prev[w] = u
                    queue.append(w)
    return out


# Planted violations: (what, file, text added after its last #include line, message).
PLANTS = [
    ("a private header from another folder", "src/steady/oncentre.c",
     '#include "../model/bicycle_priv.h"',
     "src/steady/oncentre.c:{line}: includes src/model/bicycle_priv.h, a private header of "
     "src/model/"),
    ("a lower layer including a higher public header", "src/base/curve.c",
     "#include <kcsteer/report.h>",
     "src/base/curve.c:{line}: the base layer includes kcsteer/report.h of the report layer"),
    ("a lower layer including a higher interface header", "src/base/units.c",
     '#include "../model/model.h"',
     "src/base/units.c:{line}: the base layer includes src/model/model.h of the model layer"),
    ("another folder's header that is not its interface (a new src/model/tables.h)",
     "src/steady/sweep.c", '#include "../model/tables.h"',
     "src/steady/sweep.c:{line}: includes src/model/tables.h; src/model/ is reached through "
     "model.h only"),
    ("the command line reaching into src/", "src/cli/main.c",
     '#include "../base/base.h"',
     "src/cli/main.c:{line}: includes src/base/base.h: src/cli and the library meet only in "
     "include/kcsteer/"),
    ("an include cycle between two modules (budget.c already includes steering.h)",
     "src/model/steering.c", "#include <kcsteer/budget.h>",
     "include cycle: budget.h -> steering.h -> budget.h"),
    ("a header that resolves only through another folder's include path", "src/study/target.c",
     '#include "model.h"',
     "src/study/target.c:{line}: \"model.h\" is not beside the file (each folder sees "
     "include/ and its own folder only)"),
]


def plant(root, rel, text):
    """Add @p text after the last #include of @p rel; return its line number."""
    path = os.path.join(root, rel)
    lines = open(path, encoding="utf-8").read().split("\n")
    last = max(i for i, l in enumerate(lines) if l.startswith("#include"))
    lines.insert(last + 1, text)
    open(path, "w", encoding="utf-8").write("\n".join(lines))
    return last + 2


def main():
    root = sys.argv[1]
    n = 0
    fails = 0

    def check(ok, what, notes=()):
        nonlocal n, fails
        n += 1
        for note in notes:
            print("# " + note)
        print("%s %d - %s" % ("ok" if ok else "not ok", n, what))
        fails += 0 if ok else 1

    found = analyse(root)
    new = [b for b in found if b not in KNOWN]
    gone = sorted(KNOWN - set(found))
    check(not new, "no layout violation under src/ (%d files)" % len(sources(root)), new)
    check(not gone, "every known violation still occurs (else drop it from KNOWN)", gone)

    tmp = tempfile.mkdtemp(prefix="kcs-layout-")
    try:
        for what, rel, text, message in PLANTS:
            copy = os.path.join(tmp, "tree")
            shutil.rmtree(copy, ignore_errors=True)
            shutil.copytree(os.path.join(root, "src"), os.path.join(copy, "src"))
            shutil.copytree(os.path.join(root, "include"), os.path.join(copy, "include"))
            # The one planted header that does not exist yet.
            open(os.path.join(copy, "src", "model", "tables.h"), "w").close()
            line = plant(copy, rel, text)
            expect = message.format(line=line)
            got = [b for b in analyse(copy) if b not in found]
            check(expect in got, "planted: %s is reported" % what,
                  ["expected: " + expect] + ["got: " + g for g in got] if expect not in got else [])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("1..%d" % n)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())

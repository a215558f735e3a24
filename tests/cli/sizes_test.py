#!/usr/bin/env python3
"""House-style sizes under src/: no function over 150 lines, no source file over 800.

A function's length runs from the first line of its definition (return type) to its
closing brace; a file's is its line count. Every offender is listed with its size.
In the default run (suite cli).

Usage: sizes_test.py SOURCE_ROOT
"""
import os
import re
import sys

MAX_FUNCTION = 150
MAX_FILE = 800

# A definition: from column 0, a name and its parameter list, then the body's brace.
DEFINITION = re.compile(r"^[A-Za-z_][\w \t\*]*?\b(\w+)\(([^;{}]*?)\)\s*\{", re.M)


def blank_out(code):
    """Comments, strings and character constants as spaces (newlines kept)."""
    pat = re.compile(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
    return pat.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), code)


def functions(code):
    """(name, first line, length in lines) of each function defined in @p code."""
    code = blank_out(code)
    out = []
    for m in DEFINITION.finditer(code):
        depth, i = 0, m.end() - 1
        while i < len(code):
            depth += {"{": 1, "}": -1}.get(code[i], 0)
            if depth == 0:
                break
            i += 1
        first = code.count("\n", 0, m.start()) + 1
        last = code.count("\n", 0, i) + 1
        out.append((m.group(1), first, last - first + 1))
    return out


def offenders(root):
    long_files, long_functions = [], []
    for dirpath, _, files in os.walk(os.path.join(root, "src")):
        for f in sorted(files):
            if not f.endswith((".c", ".h")):
                continue
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, root)
            code = open(path, encoding="utf-8").read()
            n = code.count("\n")
            if n > MAX_FILE:
                long_files.append("%s: %d lines (at most %d)" % (rel, n, MAX_FILE))
            for name, line, length in functions(code):
                if length > MAX_FUNCTION:
                    long_functions.append("%s:%d: %s() is %d lines (at most %d)"
                                          % (rel, line, name, length, MAX_FUNCTION))
    return sorted(long_files), sorted(long_functions)


def main():
    root = sys.argv[1]
    # The measure itself, on a function of known length.
    probe = "static int f(int a,\n          int b)\n{\n    if (a) {\n        return '}';\n    }\n" \
            "    return \"{\" [0] + b; /* } */\n}\n"
    measured = functions(probe)
    ok_probe = measured == [("f", 1, 8)]
    long_files, long_functions = offenders(root)
    print("1..3")
    print("%s 1 - a function is measured from its definition to its closing brace (%s)"
          % ("ok" if ok_probe else "not ok", measured))
    for o in long_files:
        print("# " + o)
    print("%s 2 - no source file under src/ over %d lines (%d over)"
          % ("not ok" if long_files else "ok", MAX_FILE, len(long_files)))
    for o in long_functions:
        print("# " + o)
    print("%s 3 - no function under src/ over %d lines (%d over)"
          % ("not ok" if long_functions else "ok", MAX_FUNCTION, len(long_functions)))
    return 0 if ok_probe and not long_files and not long_functions else 1


if __name__ == "__main__":
    sys.exit(main())

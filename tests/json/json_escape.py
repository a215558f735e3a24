#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# The JSON writer (kcsteer/json.h) against Python's json module: strings with quotes,
# backslashes, every control character and non-ASCII UTF-8 written by json-dump must
# parse back to exactly the bytes given, with the UTF-8 passed through unescaped; the
# layouts are the documented ones; numbers that are not finite are null and -0 is 0.
# usage: json_escape.py JSON_DUMP        (TAP output)
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
import tap  # noqa: E402  the TAP points of tests/cli
from tap import check  # noqa: E402

DUMP = sys.argv[1]


STRINGS = [
    "plain",
    "",
    'say "hi"',
    "back\\slash",
    "\\\"",
    "tab\there",
    "line\nbreak\r\n",
    "".join(chr(c) for c in range(1, 0x20)),  # every control character but NUL
    "\x7f del stays",
    "caf\u00e9 \u00b0 \u2192 \u03b4 \U0001F697",
    "/ slash",
    "a\\u0041b",  # a literal backslash-u must stay literal
]

p = subprocess.run([DUMP, *STRINGS], capture_output=True, timeout=60)
check("json-dump exits 0", p.returncode == 0, "exit %d: %r" % (p.returncode, p.stderr))
lines = p.stdout.decode("utf-8").split("\n")
# Pretty object (variable lines), then one "quoted" line, then the compact document.
q = next(i for i, l in enumerate(lines) if l.startswith('{"quoted"'))
pretty, quoted, compact = "\n".join(lines[:q]), lines[q], "\n".join(lines[q + 1:])

try:
    docs = [json.loads(pretty), json.loads(quoted), json.loads(compact)]
except ValueError as e:
    docs = None
    check("the three documents parse", False, str(e) + "\n" + p.stdout.decode("utf-8", "replace"))
if docs:
    for key, doc in zip(("pretty", "quoted", "compact"), docs):
        got = doc[key]
        check("%s: %d strings round-trip exactly" % (key, len(STRINGS)), got == STRINGS,
              "\n".join("want %r got %r" % (w, g) for w, g in zip(STRINGS, got) if w != g))
    # Escapes are the documented ones only: no \uXXXX beyond control characters, the
    # non-ASCII UTF-8 bytes appear as they are.
    raw = p.stdout
    check("non-ASCII UTF-8 passed through unescaped",
          raw.count("caf\u00e9 \u00b0 \u2192 \u03b4 \U0001F697".encode("utf-8")) == 3,
          raw.decode("utf-8", "replace"))
    check("control characters as \\u00XX, quote and backslash by a backslash",
          raw.count(b'"tab\\u0009here"') == 3 and raw.count(b'"say \\"hi\\""') == 3
          and raw.count(b'"back\\\\slash"') == 3 and raw.count(b'"\\u007f') == 0,
          raw.decode("utf-8", "replace"))
    # Pretty layout: two-space indent per level, exactly as the CLI printed before.
    want_head = '{\n  "pretty": [\n    "plain",\n    "",\n'
    check("pretty layout: one element a line, two spaces a level", pretty.startswith(want_head)
          and pretty.endswith('\n  ]\n}'), pretty[:200])
    want_compact = '{"compact": [\n  "plain",\n  "",\n'
    check("compact layout: rows array one element a line, the rest on one line",
          compact.startswith(want_compact) and '\n], "numbers": [0.1, 0, 1e+300, 1.23456789012e+14, '
          '0.333333333333, null, null, null]}\n' in compact, compact[-200:])
    nums = docs[2]["numbers"]
    check("numbers: 12 significant digits, -0 as 0, nan and +-inf as null",
          nums == [0.1, 0, 1e300, 1.23456789012e14, 0.333333333333, None, None, None]
          and str(nums[1]) == "0", repr(nums))

tap.emit(max_lines=1000)
sys.exit(0)

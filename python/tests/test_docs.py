# SPDX-License-Identifier: MIT
"""The Python examples of docs/python.md and of the README run as shown (doctest, from the
source root)."""

import doctest
import os

import pytest

from conftest import ROOT


@pytest.mark.parametrize("doc", ["docs/python.md", "README.md"])
def test_examples_run_as_shown(doc, monkeypatch):
    monkeypatch.chdir(ROOT)
    with open(os.path.join(ROOT, doc), encoding="utf-8") as f:
        text = f.read()
    test = doctest.DocTestParser().get_doctest(text, {}, doc, doc, 0)
    assert len(test.examples) >= 5, "%s has no Python example" % doc
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    out = []
    runner.run(test, out=out.append)
    assert runner.failures == 0, "".join(out)

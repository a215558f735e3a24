# SPDX-License-Identifier: MIT
"""Fixtures of the kcsteer Python tests: the source root, the command-line program (the
reference the module's values are checked against) and a runner for its JSON output."""

import json
import os
import subprocess

import pytest

ROOT = os.environ.get("KCS_SOURCE_ROOT") or os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))
CLI = os.environ.get("KCS_CLI") or os.path.join(ROOT, "build", "src", "cli", "kcsteer")


@pytest.fixture(scope="session")
def root():
    return ROOT


def cli_json(*args, codes=(0,)):
    """`kcsteer ARGS --format json` run in the source root, parsed; its exit status in codes."""
    r = subprocess.run([CLI, *args, "--format", "json"], cwd=ROOT, stdin=subprocess.DEVNULL,
                       capture_output=True, timeout=300)
    assert r.returncode in codes, r.stderr.decode()
    return json.loads(r.stdout)


def cli_run(*args):
    return subprocess.run([CLI, *args], cwd=ROOT, stdin=subprocess.DEVNULL, capture_output=True,
                          timeout=300)


@pytest.fixture(scope="session")
def sedan_path():
    return os.path.join(ROOT, "designs", "sedan.yaml")


def close(a, b, rel=1e-10, abs_=1e-13):
    """The CLI's JSON has 12 significant digits: agreement to that."""
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= max(rel * max(abs(a), abs(b)), abs_)

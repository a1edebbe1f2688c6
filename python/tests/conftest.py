"""Shared helpers: the CLI to compare against and a scratch directory.

ctest sets SDFMARCH_CLI and PYTHONPATH (python/tests/tests.cmake); run by hand:
  PYTHONPATH=build/python SDFMARCH_CLI=build/sdfmarch /usr/bin/python3 -m pytest python/tests
"""
import os
import subprocess

import pytest

import sdfmarch


def _cli_path():
    p = os.environ.get("SDFMARCH_CLI")
    if not p:  # build/python/sdfmarch/__init__.py -> build/sdfmarch
        p = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(sdfmarch.__file__))), "sdfmarch")
    return p


CLI = _cli_path()


def run_cli(*args):
    """Runs the CLI: (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def cli_error(*args):
    """The CLI's message for bad input as the texts the module may give: its
    "error: ..." line minus the prefix, or an option check's "--name: ..." line
    minus "--name: " (the option's own words) or minus "--" (the library's
    "name: ..." words)."""
    rc, _, err = run_cli(*args)
    assert rc == 2, (args, rc, err)
    line = err.splitlines()[0]
    if line.startswith("error: "):
        return {line[len("error: "):]}
    if line.startswith("--") and ": " in line:
        return {line.split(": ", 1)[1], line[2:]}
    return {line}


@pytest.fixture
def tmp(tmp_path):
    return tmp_path

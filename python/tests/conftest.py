"""Shared fixtures: the inputs, and the `tracksim` command of the same build to compare with."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

import tracksim


def _tracksim_bin() -> str:
    """The command line tool: $TRACKSIM_BIN (the test script sets it to the binary cargo
    built beside the package), else `tracksim` on PATH."""
    path = os.environ.get("TRACKSIM_BIN") or shutil.which("tracksim")
    if not path or not Path(path).exists():
        pytest.fail(
            "no tracksim binary: set TRACKSIM_BIN to target/debug/tracksim "
            "(scripts/test-all.sh does)"
        )
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs `tracksim ARGS...`; returns the CompletedProcess (text)."""
    exe = _tracksim_bin()

    def run(*args):
        return subprocess.run(
            [exe, *map(str, args)], capture_output=True, text=True, timeout=600
        )

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Runs `tracksim ARGS... --json` and decodes its output."""

    def run(*args):
        out = cli(*args, "--json")
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout)

    return run


@pytest.fixture(scope="session")
def vehicle():
    return tracksim.load_vehicle()


@pytest.fixture(scope="session")
def munson():
    return tracksim.load_course()


@pytest.fixture(scope="session")
def munson_lap(vehicle, munson):
    """One Munson lap at 30 km/h (the command's defaults), shared by the tests that read it."""
    return tracksim.lap(vehicle, munson, 30)

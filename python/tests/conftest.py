"""Shared fixtures: the tviv program (TVIV_BIN, set by ctest) to compare with, and small series."""
import json
import os
import subprocess

import pytest

import tviv


@pytest.fixture(scope="session")
def cli():
    """Runs `tviv ARGS` and returns (exit code, stdout, stderr); skips when the program is unknown."""
    binary = os.environ.get("TVIV_BIN")
    if not binary or not os.path.exists(binary):
        pytest.skip("TVIV_BIN (the tviv program) is not set: run through ctest")

    def run(*args):
        p = subprocess.run([binary, *args], capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    def run(*args):
        code, out, err = cli(*args, "--json", "--quiet")
        assert code == 0, err
        return json.loads(out)

    return run


@pytest.fixture(scope="session")
def ramp():
    return tviv.read_series("ramp")


@pytest.fixture(scope="session")
def ramp_volume(ramp):
    return tviv.extract(ramp, 8, 12)

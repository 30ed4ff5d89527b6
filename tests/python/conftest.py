"""Fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt sets the environment)."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def exe():
    """The bulbfarm executable of the same build as the module."""
    return os.environ.get("BULBFARM_EXE") or str(ROOT / "build/app/bulbfarm")


@pytest.fixture(scope="session")
def root():
    return ROOT


def cli(exe, *args, check=True, env=None):
    """Runs bulbfarm; returns the finished process (text)."""
    p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, env=env)
    if check and p.returncode != 0:
        raise AssertionError(f"bulbfarm {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
    return p

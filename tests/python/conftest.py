"""Fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt sets the environment)."""
import os
import pathlib
import subprocess
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "support"))
from png_pixels import png_pixels  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def exe():
    """The bulbfarm executable of the same build as the module."""
    return os.environ.get("BULBFARM_EXE") or str(ROOT / "build/app/bulbfarm")


@pytest.fixture(scope="session")
def root():
    return ROOT


def read_png(path):
    """An 8-bit RGB or RGBA PNG as (width, height, channels, bytes of rows), read independently of the writer
    (tests/support/png_pixels.py)."""
    w, h, n, rows = png_pixels(pathlib.Path(path).read_bytes())
    return w, h, n, b"".join(rows)


def cli(exe, *args, check=True, env=None):
    """Runs bulbfarm; returns the finished process (text)."""
    p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, env=env)
    if check and p.returncode != 0:
        raise AssertionError(f"bulbfarm {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
    return p

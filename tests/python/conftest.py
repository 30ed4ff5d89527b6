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


def read_png(path):
    """An 8-bit RGB or RGBA PNG as (width, height, channels, bytes of rows): the standard library's zlib and
    the five scanline filters, so that the test reads the file independently of the writer."""
    import struct
    import zlib

    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat = 8, b""
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            w, h, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    n = 3 if colour == 2 else 4
    raw, stride, rows, prev = zlib.decompress(idat), w * n, [], bytearray(w * n)
    for y in range(h):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - n] if i >= n else 0
            b, c = prev[i], prev[i - n] if i >= n else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, n, b"".join(rows)


def cli(exe, *args, check=True, env=None):
    """Runs bulbfarm; returns the finished process (text)."""
    p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, env=env)
    if check and p.returncode != 0:
        raise AssertionError(f"bulbfarm {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
    return p

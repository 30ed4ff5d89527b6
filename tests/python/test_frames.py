"""bulbfarm.Timeline, bulbfarm.render and bulbfarm.Frame against the CLI that runs the same code."""
import json
import os
import re
import signal
import threading
import time

import numpy as np
import pytest

import bulbfarm
from conftest import cli, read_png


def cli_hash(exe, timeline, tmp_path, *args):
    out = cli(exe, "render", timeline, "--out", tmp_path / "cli.png", *args).stdout
    return re.search(r"pixel sha1 ([0-9A-F]{40})", out).group(1)


def test_version_and_build_are_the_clis(exe):
    first = cli(exe, "--version").stdout.splitlines()
    assert first[0] == "bulbfarm " + bulbfarm.__version__
    assert first[2] == "build: " + bulbfarm.build


def test_a_render_has_the_clis_pixel_hash(exe, root, tmp_path):
    still = root / "timelines/still.json"
    frame = bulbfarm.render(still, threads=2)  # the file's own 1280x720, 4 samples
    assert (frame.width, frame.height, frame.frame) == (1280, 720, 0)
    assert frame.pixel_hash == cli_hash(exe, still, tmp_path)
    # Every SIMD path and thread count gives the same pixels, as in the CLI (scalar at a size it renders fast).
    small = bulbfarm.render(still, width=320, height=180, threads=2)
    assert small.pixel_hash == cli_hash(exe, still, tmp_path, "--width", 320, "--height", 180)
    assert bulbfarm.render(still, width=320, height=180, threads=1, simd="scalar").pixel_hash == small.pixel_hash
    # What it writes is what the CLI writes: the film's hash returned, the very bytes of the PNG.
    assert small.write(tmp_path / "py.png") == small.pixel_hash  # cli.png is the CLI's 320x180 render
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    assert frame.stats["de_evaluations"] > 0 and frame.stats["precision"] == "float"


def test_the_arrays_view_the_film(root):
    frame = bulbfarm.render(root / "timelines/still.json", width=96, height=54)
    rgba, depth, normal = frame.rgba, frame.depth, frame.normal
    assert rgba.shape == (54, 96, 4) and rgba.dtype == np.float32
    assert depth.shape == (54, 96) and normal.shape == (54, 96, 3)
    assert frame.steps.shape == frame.iterations.shape == (54, 96)
    # No copy: every array's base is the frame, two reads see one memory, and the planes are one block
    # (Z right after R, G, B, A; the normal after Z).
    assert rgba.base is frame and depth.base is frame
    assert not rgba.flags.owndata and not rgba.flags.writeable
    assert np.shares_memory(frame.rgba, rgba)
    plane = 96 * 54 * 4
    assert depth.ctypes.data == rgba.ctypes.data + 4 * plane
    assert normal.ctypes.data == depth.ctypes.data + plane
    assert frame.interior is None  # no cut faces in this scene
    # The values mean what the film says: coverage in [0, 1], depth finite exactly where a sample hit.
    alpha = rgba[..., 3]
    assert 0.1 < alpha.mean() < 0.9 and alpha.min() >= 0 and alpha.max() <= 1
    hit = np.isfinite(depth)  # the first sample's: a pixel covered by its other samples only has inf
    assert hit.any() and (alpha[hit] > 0).all()
    lengths = np.linalg.norm(normal[hit], axis=1)
    assert np.allclose(lengths, 1, atol=1e-3)
    # A view outlives the names of its frame: the film stays alive as long as an array needs it.
    view = bulbfarm.render(root / "timelines/still.json", width=32, height=18).rgba
    assert view.shape == (18, 32, 4) and np.isfinite(view).all()


def test_display_is_the_pngs_rgb(root, tmp_path):
    frame = bulbfarm.render(root / "timelines/still.json", width=96, height=54)
    rgb = frame.display()
    assert rgb.shape == (54, 96, 3) and rgb.dtype == np.uint8
    frame.write(tmp_path / "f.png")
    w, h, n, pixels = read_png(tmp_path / "f.png")
    png = np.frombuffer(pixels, np.uint8).reshape(h, w, n)
    assert (w, h) == (96, 54) and np.array_equal(rgb, png[..., :3])
    covered = frame.rgba[..., 3] > 0
    assert rgb[covered].mean() > 10 and rgb[covered].mean() > rgb[~covered].mean()
    with pytest.raises(bulbfarm.TimelineError, match="bogus"):
        frame.display(view="bogus")


def test_timelines_from_files_text_and_dicts(root, tmp_path):
    path = root / "timelines/zoom-in.json"
    tl = bulbfarm.Timeline.load(path)
    assert tl.file == str(path)
    assert tl.frames == range(0, 300) and tl.fps == 30
    d = tl.to_dict()
    assert d == json.loads(path.read_text())
    again = bulbfarm.Timeline.from_dict(d)
    assert again.content_hash == tl.content_hash
    assert bulbfarm.Timeline.from_json(path.read_text()).content_hash == tl.content_hash
    # The evaluated scene: tracks, zoom and orbit substituted, the camera moved along the zoom.
    first, last = tl.scene(0), tl.scene(299)
    assert "tracks" not in first and "zoom" not in first
    assert first["camera"]["position"] != last["camera"]["position"]
    # A dict renders as its file does.
    small = {"output": {"width": 64, "height": 36}, **{k: d[k] for k in ("camera", "objects")}}
    (tmp_path / "small.json").write_text(json.dumps(small))
    from_file = bulbfarm.render(tmp_path / "small.json").pixel_hash
    assert bulbfarm.render(small).pixel_hash == from_file
    assert bulbfarm.render(bulbfarm.Timeline.from_dict(small)).pixel_hash == from_file


def test_timeline_errors_are_the_clis(exe, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{\n  "output": {"width": 64,\n             "heigth": 36}\n}\n')
    message = cli(exe, "check", bad, check=False)
    assert message.returncode == 2
    with pytest.raises(bulbfarm.TimelineError) as caught:
        bulbfarm.Timeline.load(bad)
    e = caught.value
    assert isinstance(e, ValueError) and isinstance(e, bulbfarm.Error)
    assert (e.file, e.line, e.column, e.pointer) == (str(bad), 3, 14, "/output/heigth")
    assert e.code == 2 and "height" in e.hint  # did you mean
    assert "bulbfarm: " + str(e) == message.stderr.rstrip("\n")
    # Text and dicts carry their own names and positions.
    with pytest.raises(bulbfarm.TimelineError) as caught:
        bulbfarm.Timeline.from_json('{"output": {"width": -4}}', name="inline")
    assert (caught.value.file, caught.value.line, caught.value.pointer) == ("inline", 1, "/output/width")
    with pytest.raises(bulbfarm.TimelineError) as caught:
        bulbfarm.Timeline.from_dict({"output": {"fps": "fast"}})
    assert caught.value.file == "<dict>" and caught.value.line == 3 and caught.value.pointer == "/output/fps"
    with pytest.raises(TypeError):
        bulbfarm.Timeline.from_dict({"output": object()})
    with pytest.raises(bulbfarm.TimelineError, match="cannot open|No such file|does not exist"):
        bulbfarm.Timeline.load(tmp_path / "missing.json")


@pytest.mark.parametrize("args, named", [
    ({"width": -5}, "width"), ({"height": 0}, "height"), ({"samples": -1}, "samples"),
    ({"threads": -1}, "threads"), ({"simd": "bogus"}, "bogus"), ({"proxies": "maybe"}, "proxies"),
    ({"frame": 7}, "frame 7"), ({"frame": -2}, "frame"),
])
def test_bad_arguments_raise_value_errors_naming_them(root, args, named):
    with pytest.raises(ValueError, match=named):
        bulbfarm.render(root / "timelines/still.json", **{"width": 32, "height": 18, **args})


def test_other_failures_are_failures(root, tmp_path):
    frame = bulbfarm.render(root / "timelines/still.json", width=32, height=18)
    with pytest.raises(bulbfarm.Failure) as caught:
        frame.write(tmp_path / "no/such/dir/x.exr")
    assert caught.value.code == 1 and isinstance(caught.value, RuntimeError)
    with pytest.raises(TypeError):
        bulbfarm.render(42)


def test_ctrl_c_stops_a_render_within_half_a_second(root):
    sent = []

    def interrupt():
        time.sleep(0.5)
        sent.append(time.monotonic())
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    interrupter = threading.Thread(target=interrupt)
    interrupter.start()
    start = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            bulbfarm.render(root / "timelines/still.json", width=1920, height=1080, samples=16)
    finally:
        interrupter.join()  # a SIGINT after the test would stop the whole session
    stopped = time.monotonic()
    assert sent, "the render ended before the signal was sent"
    print(f"KeyboardInterrupt {stopped - sent[0]:.3f} s after SIGINT")
    assert stopped - sent[0] < 0.5
    assert stopped - start < 5


def test_the_gil_is_released_while_a_frame_renders(root):
    # While one thread renders, this one runs Python: with the GIL held it could not until the render ended.
    done = threading.Event()
    ticks = []

    def work():
        bulbfarm.render(root / "timelines/still.json", width=640, height=360, samples=4, threads=1)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    while not done.is_set():
        ticks.append(time.monotonic())
        time.sleep(0.005)
    worker.join()
    assert len(ticks) >= 10, f"only {len(ticks)} ticks while the render ran"


def test_two_threads_render_at_once_with_the_same_pixels(root):
    still = root / "timelines/still.json"
    expected = [bulbfarm.render(still, width=160, height=90, threads=1).pixel_hash,
                bulbfarm.render(root / "timelines/menger-view.json", width=160, height=90, threads=1).pixel_hash]
    results = [None, None]

    def work(i, path):
        results[i] = bulbfarm.render(path, width=160, height=90, threads=1).pixel_hash

    threads = [threading.Thread(target=work, args=(0, still)),
               threading.Thread(target=work, args=(1, root / "timelines/menger-view.json"))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == expected


def test_the_sweep_example_writes_a_sheet_and_a_timeline_that_checks(exe, root, tmp_path):
    import subprocess
    import sys

    p = subprocess.run([sys.executable, root / "examples/python/sweep.py", "--powers", "3,8", "--width", "64",
                        "--height", "36", "--out", tmp_path], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    sheet = (tmp_path / "sweep.png").read_bytes()
    assert sheet[:8] == b"\x89PNG\r\n\x1a\n" and int.from_bytes(sheet[16:20], "big") == 128
    assert "ok" in cli(exe, "check", tmp_path / "best.json").stdout
    assert json.loads((tmp_path / "best.json").read_text())["objects"][0]["power"] in (3, 8)

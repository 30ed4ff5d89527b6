#!/usr/bin/env python3
"""The Python module's costs, measured in one run (issue 28):
  - two frames rendered by two Python threads at once against the same two one after the other (the GIL is
    released while rendering: the ratio is at most 0.6 on two cores);
  - `import bulbfarm`, and the first compare (which loads OpenImageIO), over a bare interpreter;
  - a frame's overhead over the CLI's: render() against the render time it reports, and render + PNG in
    Python against `bulbfarm render --out X.png` (a process of its own).
Medians of alternated runs.

    /usr/bin/python3 bench/python/bench_python.py [--width 1280 --height 720 --runs 5]
"""
import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import bulbfarm

ROOT = pathlib.Path(__file__).resolve().parents[2]


def wall(fn):
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def interpreter(code):
    return wall(lambda: subprocess.run([sys.executable, "-c", code], check=True))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--width", type=int, default=1280)
    parser.add_argument("--height", type=int, default=720)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    # The same frame twice: equal work, so that two threads at once can reach half the time of the two in turn.
    scenes = [ROOT / "timelines/still.json"] * 2
    size = dict(width=args.width, height=args.height)
    exe = os.path.join(bulbfarm.tools_dir, "bulbfarm")
    print(f"bulbfarm {bulbfarm.__version__}, {bulbfarm.build}; {os.cpu_count()} cores; {args.width}x"
          f"{args.height}, {args.runs} runs, medians")

    def one_after_the_other():
        for s in scenes:
            bulbfarm.render(s, threads=1, **size)

    def at_once():
        threads = [threading.Thread(target=bulbfarm.render, args=(s,), kwargs=dict(threads=1, **size))
                   for s in scenes]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    one_after_the_other()  # warm: display tables, page cache
    serial, parallel = [], []
    for _ in range(args.runs):
        serial.append(wall(one_after_the_other))
        parallel.append(wall(at_once))
    s, p = statistics.median(serial), statistics.median(parallel)
    print(f"two frames, 1 thread each: one after the other {s:.3f} s, two Python threads at once {p:.3f} s: "
          f"{p / s:.2f}x (target <= 0.6)")

    bare, imported, reports = [], [], []
    for _ in range(args.runs):
        bare.append(interpreter("pass"))
        imported.append(interpreter("import bulbfarm"))
        reports.append(interpreter("import bulbfarm._reports"))
    b = statistics.median(bare)
    print(f"import bulbfarm: {1000 * (statistics.median(imported) - b):.0f} ms over a bare python3 "
          f"({1000 * b:.0f} ms); its compare and report module (OpenImageIO) "
          f"{1000 * (statistics.median(reports) - b):.0f} ms more when first used")

    with tempfile.TemporaryDirectory() as tmp:
        py_render, py_overhead, py_png, cli_png = [], [], [], []
        for _ in range(args.runs):
            t0 = time.perf_counter()
            frame = bulbfarm.render(scenes[0], threads=2, **size)
            t1 = time.perf_counter()
            frame.write(os.path.join(tmp, "py.png"))
            t2 = time.perf_counter()
            py_render.append(t1 - t0)
            py_overhead.append(t1 - t0 - frame.stats["seconds"])
            py_png.append(t2 - t0)
            cli_png.append(wall(lambda: subprocess.run(
                [exe, "render", str(scenes[0]), "--width", str(args.width), "--height", str(args.height),
                 "--threads", "2", "--out", os.path.join(tmp, "cli.png")], check=True, capture_output=True)))
        print(f"render(): {statistics.median(py_render):.3f} s, of which {1000 * statistics.median(py_overhead):.1f}"
              f" ms outside the render (timeline load, thread, film)")
        print(f"render + PNG: Python {statistics.median(py_png):.3f} s, `bulbfarm render --out X.png` "
              f"{statistics.median(cli_png):.3f} s (a process): {statistics.median(py_png) / statistics.median(cli_png):.2f}x")


if __name__ == "__main__":
    main()

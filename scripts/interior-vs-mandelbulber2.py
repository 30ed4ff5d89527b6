#!/usr/bin/python3
"""The latitude Mandelbulb cut open, drawn by Mandelbulber2's interior mode and by bulbfarm's cut face
coloured by the interior estimate's cycles, from one .fract file, side by side, with the two wall times.

  scripts/interior-vs-mandelbulber2.py [--bulbfarm PATH] [--size WxH] [--out PNG] [--keep DIR]

The cut: Mandelbulber2's limits box keeps y >= 0 (limits_enabled, limit_min -10 0 -10), bulbfarm's clip plane
the same half space ("clip": {"normal": [0, -1, 0]}). The camera, fov, size, iterations and formula come to
bulbfarm through import-fract; the clip and the interior palette are added to the imported timeline (its
import does not translate interior_mode or the limits). Mandelbulber2 runs with HOME in a scratch directory
and writes its 16-bit PNG, bulbfarm its display-referred PNG; both use every core.
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PALETTE = [[0.95, 0.75, 0.30], [0.20, 0.65, 0.75], [0.85, 0.30, 0.55], [0.45, 0.75, 0.30], [0.35, 0.40, 0.90],
           [0.95, 0.45, 0.20]]


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def fract(width, height, cut):
    lines = [f"image_width {width};", f"image_height {height};", "detail_level 1;", "camera -1.3 -3.4 1;",
             "target 0 0 0;", "camera_top 0 0 1;", "fov 0.75;", "N 10;", "glow_enabled false;",
             "antialiasing_enabled false;", "formula_1 2;"]
    if cut:
        lines += ["interior_mode true;", "limits_enabled true;", "limit_min -10 0 -10;", "limit_max 10 10 10;"]
    return ("# Mandelbulber settings file\n# version 2.20\n# only modified parameters\n[main_parameters]\n" +
            "\n".join(lines) + "\n[fractal_1]\npower 8;\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bulbfarm", default=os.path.join(REPO, "build", "app", "bulbfarm"))
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--out", default=os.path.join(REPO, "docs", "interior-vs-mandelbulber2.png"))
    ap.add_argument("--keep", help="keep the files in this directory")
    a = ap.parse_args()
    width, height = (int(v) for v in a.size.split("x"))
    work = a.keep or tempfile.mkdtemp(prefix="bulbfarm-interior-")
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, HOME=os.path.join(work, "home"))
    os.makedirs(env["HOME"], exist_ok=True)

    theirs = os.path.join(work, "cut.fract")
    open(theirs, "w").write(fract(width, height, True))
    plain = os.path.join(work, "plain.fract")
    open(plain, "w").write(fract(width, height, False))
    timeline = os.path.join(work, "cut.json")
    run([a.bulbfarm, "import-fract", plain, "--out", timeline, "--force"])
    tl = json.load(open(timeline))
    obj = tl["objects"][0]
    obj["clip"] = {"normal": [0, -1, 0], "offset": 0}
    obj.setdefault("material", {})["interior_palette"] = PALETTE
    json.dump(tl, open(timeline, "w"), indent=1)

    mb2_out = os.path.join(work, "mb2")
    t0 = time.perf_counter()
    run(["mandelbulber2", "-n", "-f", "png16alpha", "-o", mb2_out, theirs], env=env, stdin=subprocess.DEVNULL)
    t_mb2 = time.perf_counter() - t0
    ours = os.path.join(work, "ours.png")
    t0 = time.perf_counter()
    run([a.bulbfarm, "render", timeline, "--out", ours])
    t_ours = time.perf_counter() - t0
    mb2_png = mb2_out + ".png"
    run(["oiiotool", mb2_png, "--ch", "R,G,B", "-d", "uint8", ours, "--ch", "R,G,B", "--mosaic", "2x1",
         "--resize", f"{width}x{height // 2}", "-o", a.out])
    print(f"cut-away latitude Mandelbulb, power 8, N 10, {width}x{height}: Mandelbulber2 interior mode {t_mb2:.2f} s, "
          f"bulbfarm cut face by the interior estimate {t_ours:.2f} s ({t_mb2 / t_ours:.1f}x); left Mandelbulber2, "
          f"right bulbfarm -> {a.out}")


if __name__ == "__main__":
    main()

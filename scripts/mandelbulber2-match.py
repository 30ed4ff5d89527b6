#!/usr/bin/python3
"""Renders each formula the library shares with Mandelbulber2 (and two hybrids) in both renderers from one
.fract file, which bulbfarm reads through `bulbfarm import-fract`, and compares what they draw.

  scripts/mandelbulber2-match.py --check            silhouettes at 320x180: intersection over union of the
                                                    alpha masks per case; exit 1 if any is below 0.97
  scripts/mandelbulber2-match.py --bench [--rounds N]
                                                    wall time of each at 1280x720, the two alternated, medians
  scripts/mandelbulber2-match.py --check|--bench --deep DEPTH
                                                    the latitude Mandelbulb at a deep camera on its surface
                                                    (find-zoom --depth DEPTH, its last frame), both ways
  options: --bulbfarm PATH, --only NAME[,NAME], --keep DIR (keep the files), --size WxH

Matched settings: Mandelbulber2 with antialiasing, ambient occlusion and glow off (its defaults otherwise, N
250, its default bailouts); the camera, fov, image size, iterations, formula and detail level come to
bulbfarm through import-fract, so the comparison tests the import too. Both use every core. Mandelbulber2
runs with HOME in a scratch directory, so it leaves no settings behind.

Mandelbulber2 casts a pixel's ray through its corner, bulbfarm through its centre. For the silhouettes, the
check renders Mandelbulber2 at twice the size with half the detail level (so its epsilon, distance x fov /
(height x detail level), is bulbfarm's) and keeps its odd pixels: their rays are exactly bulbfarm's. The
.fract that bulbfarm imports is the one at the compared size and detail level 1.
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
THRESHOLD = 0.97
# Cases with a stated lower threshold, and why. Ides has no derivative: both take the delta DE, across the
# hard steps of its map (coordinates damped inside |x|, |z| < 2.5), where the gradient depends on the
# difference step: Mandelbulber2 differentiates in double with 1e-5 of the detail size, bulbfarm with a
# fixed relative step its precision can resolve, so the dust of tiny pieces differs.
STATED = {"ides": 0.88}

# Keys a case adds to [fractal_1] (or per slot) beyond the formula's defaults. The kaleidoscopic IFS draws
# a point with Mandelbulber2's defaults; its octahedron preset is what people start from.
EXTRA = {
    "kaleidoscopic_ifs": "IFS_scale 2;\nIFS_offset 1 0 0;\nIFS_abs_x true;\nIFS_abs_y true;\nIFS_abs_z true;\n"
                         "IFS_direction_5 1 -1 0;\nIFS_direction_6 1 0 -1;\nIFS_direction_7 0 1 -1;\n"
                         "IFS_enabled_5 true;\nIFS_enabled_6 true;\nIFS_enabled_7 true;\n",
    "mandelbulb_latitude": "power 8;\n",
}

# Cases framed from somewhere other than their bound (the pseudo-Kleinian is an unbounded set, seen from
# inside it).
RADIUS = {"pseudo_kleinian": 1.2}

HYBRIDS = {
    # name: (slots as (formula, iterations), repeat_from (Mandelbulber2's, 1-based), bound radius)
    "hybrid_box_bulb": ([("mandelbox", 2), ("mandelbulb_latitude", 1)], 1, 4.0),
    "hybrid_surf_menger": ([("amazing_surf", 1), ("menger_sponge", 1)], 1, 3.0),
}


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def fract_text(width, height, radius, formula_lines, fractal_sections, detail_level=1.0, view=None):
    """view: (camera, target, Mandelbulber2's fov) for a deep camera; None frames the bound from outside."""
    cam, target, fov = view or ([radius * 1.2, -radius * 2.4, radius * 1.0], [0, 0, 0], 1)
    main = [
        f"image_width {width};", f"image_height {height};", f"detail_level {detail_level:g};",
        "camera %s;" % " ".join("%.17g" % v for v in cam), "target %s;" % " ".join("%.17g" % v for v in target),
        "camera_top 0 0 1;", f"fov {fov:.17g};",
        "N 250;", "ambient_occlusion_enabled false;", "glow_enabled false;", "antialiasing_enabled false;",
    ] + formula_lines
    text = "# Mandelbulber settings file\n# version 2.20\n# only modified parameters\n[main_parameters]\n"
    text += "\n".join(main) + "\n"
    for slot, body in fractal_sections:
        if body:
            text += f"[fractal_{slot}]\n{body}"
    return text


def cases(catalog, only):
    out = []
    by_name = {f["name"]: f for f in catalog}
    for f in catalog:
        if "mandelbulber2_id" not in f:
            continue
        out.append((f["name"], [f"formula_1 {f['mandelbulber2_id']};"], [(1, EXTRA.get(f["name"], ""))],
                    RADIUS.get(f["name"], f["bound_radius"])))
    for name, (slots, repeat_from, radius) in HYBRIDS.items():
        lines = ["hybrid_fractal_enable true;", f"repeat_from {repeat_from};"]
        sections = []
        for i, (formula, iterations) in enumerate(slots, 1):
            lines.append(f"formula_{i} {by_name[formula]['mandelbulber2_id']};")
            if iterations != 1:
                lines.append(f"formula_iterations_{i} {iterations};")
            sections.append((i, EXTRA.get(formula, "")))
        out.append((name, lines, sections, radius))
    return [c for c in out if not only or c[0] in only]


def alpha_mask(image, work, tag):
    """The alpha channel as a list of booleans (alpha > 0.5), through oiiotool and a binary PGM."""
    pgm = os.path.join(work, tag + ".pgm")
    run(["oiiotool", image, "--ch", "A", "-d", "uint8", "-o", pgm])
    data = open(pgm, "rb").read()
    fields, pos = [], 0
    while len(fields) < 4:  # P5, width, height, maxval, each after whitespace (no comments from OIIO)
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    width, height = int(fields[1]), int(fields[2])
    pixels = data[pos + 1:pos + 1 + width * height]
    return width, height, [p > 127 for p in pixels]


def render_both(case, work, bulbfarm, width, height, env, pixel_centres, view=None):
    """pixel_centres: render Mandelbulber2 at twice the size (see the module's doc) for the silhouettes,
    and ours to an EXR (its alpha is the coverage); otherwise (the timing) each writes its PNG, as a user
    of either would: Mandelbulber2's 16-bit with alpha, ours the 8-bit display-referred one."""
    name, lines, sections, radius = case
    fract = os.path.join(work, name + ".fract")
    open(fract, "w").write(fract_text(width, height, radius, lines, sections, view=view))
    timeline = os.path.join(work, name + ".json")
    run([bulbfarm, "import-fract", fract, "--out", timeline, "--force"])
    mb2_fract = fract
    if pixel_centres:
        mb2_fract = os.path.join(work, name + ".x2.fract")
        open(mb2_fract, "w").write(
            fract_text(2 * width, 2 * height, radius, lines, sections, detail_level=0.5, view=view))
    mb2_out = os.path.join(work, name + ".mb2")
    t0 = time.perf_counter()
    run(["mandelbulber2", "-n", "-f", "png16alpha", "-o", mb2_out, mb2_fract], env=env, stdin=subprocess.DEVNULL)
    mb2_seconds = time.perf_counter() - t0
    ours = os.path.join(work, name + (".bulbfarm.exr" if pixel_centres else ".bulbfarm.png"))
    t0 = time.perf_counter()
    run([bulbfarm, "render", timeline, "--out", ours])
    ours_seconds = time.perf_counter() - t0
    return mb2_out + ".png", ours, mb2_seconds, ours_seconds


def deep_view(case, work, bulbfarm, depth):
    """A deep camera on the case's own surface: bulbfarm's find-zoom from the standard framing down to
    `depth` (end distance / start distance), its last frame; as (camera, target, Mandelbulber2's fov)."""
    name, lines, sections, radius = case
    start_fract = os.path.join(work, name + ".start.fract")
    open(start_fract, "w").write(fract_text(320, 180, radius, lines, sections))
    start, zoom = os.path.join(work, name + ".start.json"), os.path.join(work, name + ".zoom.json")
    run([bulbfarm, "import-fract", start_fract, "--out", start, "--force"])
    run([bulbfarm, "find-zoom", start, "--depth", "%g" % depth, "--frames", "30", "--out", zoom, "--force"])
    timeline = json.load(open(zoom))
    last = {t["path"]: t["keys"][-1]["value"] for t in timeline.get("tracks", [])}
    camera = timeline["camera"]
    position = last.get("/camera/position", camera["position"])
    target = last.get("/camera/target", camera["target"])
    vertical_fov = math.radians(last.get("/camera/fov", camera.get("fov", 40)))
    return position, target, 2 * math.tan(vertical_fov / 2)  # import-fract: fov = 2 atan(mb2 fov / 2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true")
    mode.add_argument("--bench", action="store_true")
    ap.add_argument("--bulbfarm", default=os.path.join(REPO, "build", "app", "bulbfarm"))
    ap.add_argument("--only", default="")
    ap.add_argument("--keep", default="")
    ap.add_argument("--size", default="")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--deep", type=float, default=0.0)
    a = ap.parse_args()
    if shutil.which("mandelbulber2") is None:
        sys.exit("mandelbulber2-match.py: mandelbulber2 is not installed (scripts/setup.sh installs it)")
    if shutil.which("oiiotool") is None:
        sys.exit("mandelbulber2-match.py: oiiotool is not installed (scripts/setup.sh installs it)")
    width, height = (320, 180) if a.check else (1280, 720)
    if a.size:
        width, height = (int(v) for v in a.size.split("x"))
    work = a.keep or tempfile.mkdtemp(prefix="bulbfarm-mb2-")
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, HOME=os.path.join(work, "home"))
    os.makedirs(env["HOME"], exist_ok=True)
    catalog = json.loads(run([a.bulbfarm, "formulas", "--json"]).stdout)
    chosen = cases(catalog, set(filter(None, a.only.split(","))))
    failed = []
    view = None
    try:
        if a.deep:
            chosen = [c for c in chosen if c[0] == "mandelbulb_latitude"]
            view = deep_view(chosen[0], work, a.bulbfarm, a.deep)
            print("deep camera (find-zoom --depth %g, its last frame): camera %s target %s fov %.6g" % (
                a.deep, " ".join("%.9g" % v for v in view[0]), " ".join("%.9g" % v for v in view[1]), view[2]))
        if a.check:
            print(f"{'case':24} {'IoU':>6} {'ours':>7} {'theirs':>7}   (covered pixels at {width}x{height})")
            for case in chosen:
                theirs_png, ours_exr, _, _ = render_both(case, work, a.bulbfarm, width, height, env, True, view)
                w1, h1, theirs = alpha_mask(theirs_png, work, case[0] + ".mb2")
                theirs = [theirs[(2 * y + 1) * w1 + 2 * x + 1] for y in range(h1 // 2) for x in range(w1 // 2)]
                w1, h1 = w1 // 2, h1 // 2
                w2, h2, ours = alpha_mask(ours_exr, work, case[0] + ".ours")
                if (w1, h1) != (w2, h2):
                    failed.append(case[0])
                    print(f"{case[0]:24} size differs: {w1}x{h1} against {w2}x{h2}")
                    continue
                inter = sum(1 for x, y in zip(ours, theirs) if x and y)
                union = sum(1 for x, y in zip(ours, theirs) if x or y)
                iou = inter / union if union else 0.0
                need = STATED.get(case[0], THRESHOLD)
                flag = "" if iou >= need else "  <- below %.2f" % need
                if case[0] in STATED:
                    flag += "  (stated threshold %.2f: see STATED)" % need
                print(f"{case[0]:24} {iou:6.3f} {sum(ours):7d} {sum(theirs):7d}{flag}")
                if iou < need:
                    failed.append(case[0])
        else:
            print(f"{'case':24} {'Mandelbulber2 s':>16} {'bulbfarm s':>11} {'ratio':>7}   (medians of {a.rounds}, "
                  f"{width}x{height}, alternated)")
            for case in chosen:
                mb2_times, our_times = [], []
                for _ in range(a.rounds):
                    _, _, t_mb2, t_ours = render_both(case, work, a.bulbfarm, width, height, env, False, view)
                    mb2_times.append(t_mb2)
                    our_times.append(t_ours)
                m, o = statistics.median(mb2_times), statistics.median(our_times)
                print(f"{case[0]:24} {m:16.3f} {o:11.3f} {m / o:6.1f}x")
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
    if failed:
        print("below the threshold: " + ", ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

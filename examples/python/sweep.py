#!/usr/bin/env python3
"""A power sweep of a Mandelbulb scene: one frame per power, a contact sheet of them, and the timeline of
the power whose frame shows the most detail.

    python3 examples/python/sweep.py                          # timelines/still.json, powers 2 to 12
    python3 examples/python/sweep.py --scene S.json --powers 3,5,8 --width 480 --height 270 --out sweep/

Writes OUT/sweep.png (the sheet, titled by row order: powers left to right, top to bottom) and
OUT/best.json (the scene at the best power, ready for `bulbfarm render` or `bulbfarm run`).
"""
import argparse
import copy
import json
import pathlib
import struct
import sys
import zlib

import numpy as np

import bulbfarm


def write_png(path, rgb):
    """An 8-bit RGB PNG from an H x W x 3 uint8 array, with the standard library alone."""
    h, w, _ = rgb.shape
    rows = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))  # filter 0 on every row

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(rows, 6)) + chunk(b"IEND", b"")
    pathlib.Path(path).write_bytes(png)


def detail(frame):
    """How much there is to see: the mean absolute Laplacian of the displayed luminance where the fractal
    covers the frame, times how much of it the fractal covers (a blob and a speck both score low)."""
    luma = frame.display().astype(np.float32) @ np.array([0.2126, 0.7152, 0.0722], np.float32)
    laplacian = np.abs(4 * luma[1:-1, 1:-1] - luma[:-2, 1:-1] - luma[2:, 1:-1] - luma[1:-1, :-2] - luma[1:-1, 2:])
    covered = frame.rgba[1:-1, 1:-1, 3] > 0.5
    return float(laplacian[covered].mean() * covered.mean()) if covered.any() else 0.0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = pathlib.Path(__file__).resolve().parents[2]
    parser.add_argument("--scene", default=here / "timelines/still.json", help="a scene whose first object "
                        "is a mandelbulb (default: timelines/still.json)")
    parser.add_argument("--powers", default="2,3,4,5,6,7,8,9,10,11,12", help="comma-separated powers")
    parser.add_argument("--width", type=int, default=320)
    parser.add_argument("--height", type=int, default=180)
    parser.add_argument("--columns", type=int, default=4)
    parser.add_argument("--out", default="sweep", help="output directory (default: sweep/)")
    args = parser.parse_args()

    scene = bulbfarm.Timeline.load(args.scene).to_dict()
    if scene.get("objects", [{}])[0].get("type") != "mandelbulb":
        sys.exit(f"sweep: the first object of {args.scene} is not a mandelbulb")
    powers = [float(p) for p in args.powers.split(",")]
    tiles, scores = [], []
    for power in powers:
        variant = copy.deepcopy(scene)
        variant["objects"][0]["power"] = power
        frame = bulbfarm.render(variant, width=args.width, height=args.height)
        tiles.append(frame.display())
        scores.append(detail(frame))
        print(f"power {power:g}: detail {scores[-1]:.2f}, {frame.stats['seconds']:.2f} s, {frame.pixel_hash}")

    columns = min(args.columns, len(tiles))
    blank = np.zeros_like(tiles[0])
    tiles += [blank] * (-len(tiles) % columns)
    sheet = np.concatenate([np.concatenate(tiles[r:r + columns], axis=1) for r in range(0, len(tiles), columns)])
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_png(out / "sweep.png", sheet)

    best = powers[int(np.argmax(scores))]
    scene["objects"][0]["power"] = best
    (out / "best.json").write_text(json.dumps(scene, indent=2) + "\n")
    bulbfarm.Timeline.load(out / "best.json")  # it must pass `check`, as the CLI would load it
    print(f"best: power {best:g}; wrote {out / 'sweep.png'} and {out / 'best.json'}")


if __name__ == "__main__":
    main()

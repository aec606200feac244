#!/usr/bin/env python3
"""Writes the binary seed corpora of fuzz/ (depth_decode, reproject, reproject_runs) in the byte layout that
fuzz/fuzz_input.h reads, and copies clips/*.json into corpus/clip_parser. Deterministic; rerun
after changing that layout. Files the fuzzers added (crash regressions) are left alone."""
import math
import pathlib
import random
import shutil
import struct

ROOT = pathlib.Path(__file__).resolve().parent
INTERESTING = [0.0, -0.0, 1e-45, 1e-40, 1.1754943508222875e-38, 1e-30, 1e-7, 1e-3, 0.01, 0.065,
               0.1, 0.5, 1.0, 2.0, 6.0, 10.0, 100.0, 1000.0, 1e4, 1e5, 1e7, 1e10, 1e30,
               3.4028234663852886e38, 1e300, math.inf, -math.inf, math.nan, -1.0, -1e30, 1e-300, 255.0]


def value(x):
    """A selector byte for a table value, else 0xff and a raw float."""
    for i, t in enumerate(INTERESTING):
        if (math.isnan(x) and math.isnan(t)) or (x == t and math.copysign(1, x) == math.copysign(1, t)):
            return bytes([i])
    return b"\xff" + struct.pack("<f", x)


def sample(x):
    """A depth sample: table value, the smooth code 0.05 + 0.1 * (s - 32), or a raw float."""
    if not math.isnan(x) and 0.05 <= x <= 22.25 and abs((x - 0.05) / 0.1 - round((x - 0.05) / 0.1)) < 1e-6:
        return bytes([32 + round((x - 0.05) / 0.1)])
    b = value(x)
    return b if len(b) == 1 else b"\xff" + b[1:]


def encoding(kind, conv=0, code=0, near=0.1, far=1000.0, scale=1.0, sentinel=None):
    b = bytes([kind, conv, code]) + value(near) + value(far) + value(scale)
    return b + (b"\x01" + value(sentinel) if sentinel is not None else b"\x00")


def rig(focal=1000.0, b=0.065, zc=10.0, zmin=0.0, back=None, front=None):
    out = value(focal) + value(b) + value(zc) + value(zmin)
    out += bytes([(back is not None) | ((front is not None) << 1)])
    if back is not None:
        out += value(back)
    if front is not None:
        out += value(front)
    return out


EXTREMES = [0.0, -0.0, -1.0, math.nan, math.inf, -math.inf, 1e-45, 1e-40, 1e30, 3.4028234663852886e38,
            0.1, 10.0]


def write(folder, name, data):
    d = ROOT / "corpus" / folder
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


def depth_seeds():
    rng = random.Random(7)
    kinds = [(0, 0, "z"), (1, 0, "distance"), (2, 0, "zbuffer-d3d"), (2, 1, "zbuffer-gl"),
             (2, 2, "zbuffer-reverse"), (3, 0, "inverse"), (4, 0, "disparity")]
    for kind, conv, name in kinds:
        normalized = kind in (2, 3)
        smooth = [0.05 + 0.1 * i for i in range(0, 200, 7)]
        if normalized:
            smooth = [0.0, 0.5, 1.0, 1e-7, 0.1, 1e-3]
        row = bytes([len(smooth) + len(EXTREMES), 8, 3]) + b"".join(sample(v) for v in smooth + EXTREMES)
        write("depth_decode", name, encoding(kind, conv, far=math.inf if conv == 2 else 1000.0) + rig() + row)
        clamped = rig(zmin=0.5, back=10.0, front=0.0)
        write("depth_decode", name + "-clamped", encoding(kind, conv, sentinel=0.0) + clamped + row)
    # 8-bit codes, and a rig near its limits (huge focal, tiny convergence).
    codes = bytes([40, 1, 0]) + bytes(rng.randrange(32, 255) for _ in range(40))
    write("depth_decode", "zbuffer-8bit", encoding(2, 0, code=1, near=1.0, far=100.0) + rig() + codes)
    write("depth_decode", "rig-extreme", encoding(0) + rig(focal=1e10, b=1e7, zc=1e-30) + codes)


def reproject_seed(name, enc, rg, w, margin, h, ch, fill, filt, bands, outputs, eyes, depth_fn, rng):
    b = enc + rg + bytes([w, margin, h, ch, fill, filt, bands, outputs]) + eyes
    for y in range(h):
        b += bytes(rng.randrange(16, 256) for _ in range(w * ch))
        b += b"".join(sample(depth_fn(x, y)) for x in range(w))
    write("reproject", name, b)


def reproject_seeds():
    rng = random.Random(11)
    step = lambda x, y: 2.05 if 10 <= x < 20 else 20.05  # a foreground slab: disocclusions
    noise = lambda x, y: 0.05 + 0.1 * rng.randrange(0, 200)  # every pixel a depth edge
    ramp = lambda x, y: 0.55 + 0.5 * x
    extreme = lambda x, y: EXTREMES[(x + y) % len(EXTREMES)]
    center, left = b"\x00", b"\x01"
    n = 0
    for fill in range(3):
        for filt in range(3):
            for fn, tag in ((step, "step"), (noise, "noise")):
                reproject_seed(f"{tag}-fill{fill}-filter{filt}", encoding(0), rig(), 32, 0, 2, 1 + n % 4,
                               fill, filt, 1 + n % 3, 3, center if n % 2 else left, fn, rng)
                n += 1
    reproject_seed("overscan-clamped", encoding(0), rig(zmin=1.0, back=4.0, front=4.0), 36, 2, 3, 4, 0, 1, 2, 3,
                   center, step, rng)
    reproject_seed("wide-parallax", encoding(0), rig(focal=1e5), 24, 0, 2, 1, 1, 2, 1, 3, center, ramp, rng)
    reproject_seed("extreme-depths", encoding(0), rig(), 24, 0, 3, 3, 0, 2, 1, 3, center, extreme, rng)
    reproject_seed("disparity", encoding(4, scale=-0.25, sentinel=0.0), rig(), 30, 0, 2, 3, 0, 1, 1, 3,
                   b"\x02" + bytes([128 + 32]), lambda x, y: 0.05 + 0.1 * (40 + (x // 10) * 40), rng)
    reproject_seed("zbuffer-1x1", encoding(2), rig(), 1, 0, 1, 1, 0, 1, 1, 3, center, lambda x, y: 0.5, rng)
    reproject_seed("zero-clamps", encoding(0), rig(back=0.0, front=0.0), 16, 0, 1, 2, 2, 0, 1, 3,
                   b"\x03" + bytes([128 - 16, 128 + 48]), noise, rng)


def reproject_runs_seed(name, enc, rg, w, margin, h, ch, fill, filt, bands, outputs, eyes, runs):
    """runs(y): (length, depth) pairs covering the row's w pixels."""
    b = enc + rg + bytes([w - 33, margin, h, ch, fill, filt, bands, outputs]) + eyes
    for y in range(h):
        b += bytes([y + 1])  # colour seed
        for length, z in runs(y):
            b += bytes([length - 1]) + sample(z)
    write("reproject_runs", name, b)


def reproject_runs_seeds():
    center, left = b"\x00", b"\x01"
    wall = lambda y: [(60, 20.05), (40, 2.05), (80, 20.05), (24, 6.05), (50, 20.05)]  # 254 px
    near_first = lambda y: [(90, 1.05), (100, 20.05), (64, 3.05)]
    extremes = lambda y: [(70, 10.05), (1, math.nan), (60, 10.05), (1, math.inf), (50, 0.0), (72, 5.05)]
    n = 0
    for fill in range(3):
        for filt in range(3):
            runs = (wall, near_first, extremes)[n % 3]
            reproject_runs_seed(f"runs-fill{fill}-filter{filt}", encoding(0), rig(), 254, n % 2 * 2, 2, 1 + n % 4,
                                fill, filt, 1 + n % 3, 3 if n % 2 else 1, center if n % 2 else left, runs)
            n += 1
    reproject_runs_seed("runs-clamped", encoding(0), rig(zmin=3.0, back=6.0, front=6.0), 254, 0, 2, 4, 0, 1, 1, 3,
                        center, wall)
    reproject_runs_seed("runs-disparity", encoding(4, scale=-0.25, sentinel=0.0), rig(), 254, 0, 2, 4, 0, 1, 1, 3,
                        b"\x02" + bytes([128 + 32]), lambda y: [(100, 4.05), (54, 0.0), (100, 12.05)])


def clip_seeds():
    d = ROOT / "corpus" / "clip_parser"
    d.mkdir(parents=True, exist_ok=True)
    for clip in sorted((ROOT.parent / "clips").glob("*.json")):
        shutil.copyfile(clip, d / clip.name)


if __name__ == "__main__":
    depth_seeds()
    reproject_seeds()
    reproject_runs_seeds()
    clip_seeds()

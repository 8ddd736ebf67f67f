#!/usr/bin/env python3
"""Sun shadows over a real DEM with hfembree: one occlusion ray a height sample, towards the sun.

    PYTHONPATH=build/python python3 examples/python/shadows.py ../shared/dem/N44W072.hgt -o shadows.png

Every sample (i, j) sends a ray from just above itself (--lift) towards the sun, given by its azimuth
(degrees clockwise from north, +y) and elevation above the horizon. Heightfield.occluded() answers all of
them at once; the mask is written as an 8-bit PNG (255 lit, 0 in shadow; --shaded multiplies the lit part by
the cosine of the sun on the surface) with north at the top, through hfembree.write_image (OpenImageIO,
the project's own image writer, so no imaging package is needed).
"""
import argparse
import os
import pathlib
import sys
import time

import numpy as np

import hfembree


def default_dem():
    shared = os.environ.get("HFE_SHARED_DIR") or pathlib.Path(__file__).resolve().parents[2].parent / "shared"
    return pathlib.Path(shared) / "dem" / "N44W072.hgt"


def sun_direction(azimuth_deg, elevation_deg):
    az, el = np.radians(azimuth_deg), np.radians(elevation_deg)
    return np.array([np.sin(az) * np.cos(el), np.cos(az) * np.cos(el), np.sin(el)])


def shadow_rays(hf, azimuth_deg, elevation_deg, lift=None, step=1):
    """Origins (one a sample of every step-th row and column, row j = y) and the sun direction, float32.
    lift: metres above the sample (default 1% of the spacing)."""
    if lift is None:
        lift = 0.01 * min(hf.dx, hf.dy)
    i = np.arange(0, hf.nx, step)
    j = np.arange(0, hf.ny, step)
    # The vertices exactly as the library computes them: x0 + float32(i) * dx in float32.
    xs = np.float32(hf.x0) + i.astype(np.float32) * np.float32(hf.dx)
    ys = np.float32(hf.y0) + j.astype(np.float32) * np.float32(hf.dy)
    X, Y = np.meshgrid(xs, ys)
    Z = hf.heights[np.ix_(j, i)] + np.float32(lift)
    origins = np.stack([X, Y, Z], axis=-1).reshape(-1, 3).astype(np.float32)
    directions = np.broadcast_to(sun_direction(azimuth_deg, elevation_deg).astype(np.float32), origins.shape)
    return origins, directions, (len(j), len(i))


def hillshade(hf, azimuth_deg, elevation_deg, step=1):
    """cos(sun, surface normal) of the central-difference normal at each sample, clipped to [0, 1]."""
    gy, gx = np.gradient(hf.heights.astype(np.float64), hf.dy, hf.dx)
    n = np.stack([-gx, -gy, np.ones_like(gx)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return np.clip(n @ sun_direction(azimuth_deg, elevation_deg), 0, 1)[::step, ::step]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("dem", nargs="?", default=str(default_dem()), help="any file hfembree.load reads")
    p.add_argument("-o", "--output", default="shadows.png")
    p.add_argument("--azimuth", type=float, default=225.0, help="degrees clockwise from north (default 225, SW)")
    p.add_argument("--elevation", type=float, default=8.0, help="degrees above the horizon (default 8)")
    p.add_argument("--lift", type=float, default=None, help="ray origin above each sample (default 1%% of dx)")
    p.add_argument("--step", type=int, default=1, help="trace every step-th sample of each row and column")
    p.add_argument("--spacing", type=float, default=None, help="sample spacing of a raster without one")
    p.add_argument("--height-scale", type=float, default=None)
    p.add_argument("--shaded", action="store_true", help="shade the lit part by the sun's cosine")
    a = p.parse_args(argv)
    if a.step < 1 or not (0 < a.elevation <= 90):
        p.error("--step must be >= 1 and --elevation in (0, 90]")

    t0 = time.perf_counter()
    hf = hfembree.load(a.dem, voids="interpolate", spacing=a.spacing, height_scale=a.height_scale)
    t1 = time.perf_counter()
    origins, directions, shape = shadow_rays(hf, a.azimuth, a.elevation, a.lift, a.step)
    shadow = hf.occluded(origins, directions).reshape(shape)
    t2 = time.perf_counter()

    lit = (~shadow).astype(np.float64)
    if a.shaded:
        lit *= hillshade(hf, a.azimuth, a.elevation, a.step)
    image = np.round(255 * lit).astype(np.uint8)[::-1]  # row j = y (south first) -> north at the top
    hfembree.write_image(a.output, image)
    print(f"{a.dem}: {hf.nx}x{hf.ny} samples, {shadow.size} rays, sun at azimuth {a.azimuth:g} deg, "
          f"elevation {a.elevation:g} deg: {100 * shadow.mean():.1f}% in shadow. "
          f"load {t1 - t0:.2f} s, trace {t2 - t1:.3f} s ({shadow.size / (t2 - t1) / 1e6:.2f} Mrays/s) -> {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

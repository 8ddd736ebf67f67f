#!/usr/bin/env python3
"""The sky-view factor and a horizon over a DEM or SRTM tiles with hfembree, tile by tile through dask.

    PYTHONPATH=build/python python3 examples/python/sky_view.py ../shared/dem/N44W072.hgt -o out/
    python3 examples/python/sky_view.py N46E007.hgt N46E008.hgt --max-distance 20000 --scheduler host:8786

Writes, north at the top:
- sky_view.png: the sky-view factor (HORAYZON's slope-aware one), 8-bit, its lowest value (to 0.05
  below) as black and 1 as white;
- horizon_<azimuth>.png: the horizon's elevation angle in one azimuth, 0..--horizon-scale degrees as 0..255;
- sky_view.tif and horizon_<azimuth>.tif, float32 GeoTIFFs, where the input is georeferenced (SRTM tiles,
  named by their south-west corner): geographic WGS 84 (EPSG:4326), each pixel the area around its sample,
  so that GDAL and QGIS place them as the tiles (written with tifffile, Debian's python3-tifffile).

One DEM file (any format hfembree.load reads) or several .hgt tiles covering a rectangle of degrees (a
mosaic, hfembree.dask.srtm_mosaic). The work is split into --tile x --tile chunks, each with a halo of
--max-distance; by default they run on this machine one after another (each on all cores), with a progress
bar; --scheduler ADDRESS sends them to a dask.distributed cluster instead.
"""
import argparse
import math
import pathlib
import sys
import time

import dask
import dask.array as da
import numpy as np

import hfembree
import hfembree.dask as hd

def heights_and_placement(paths, tile):
    """The heights as a dask array (row j = y, north up), their placement and, for SRTM tiles, the
    degrees of the south-west sample and the sample spacing in degrees."""
    if all(p.suffix.lower() == ".hgt" for p in paths):
        heights, placement = hd.srtm_mosaic(paths, voids="interpolate")
        corners = [hd.srtm_tile_corner(p) for p in paths]
        step = 1.0 / (heights.shape[1] - 1) * (len({c[1] for c in corners}))
        geo = (min(c[0] for c in corners), min(c[1] for c in corners), step)
        return heights.rechunk(tile), placement, geo
    if len(paths) != 1:
        raise SystemExit("sky_view.py: give one DEM file, or SRTM .hgt tiles only")
    hf = hfembree.load(str(paths[0]), voids="interpolate")
    placement = dict(x0=hf.x0, y0=hf.y0, dx=hf.dx, dy=hf.dy)
    return da.from_array(np.array(hf.heights), chunks=tile), placement, None


def write_png(path, values, lo, hi):
    scaled = np.clip((values - lo) / (hi - lo), 0, 1)
    pixels = np.round(255 * scaled[::-1]).astype(np.uint8)  # row 0 north
    hfembree.write_image(str(path), np.ascontiguousarray(pixels))


# GeoTIFF's tags and keys (GeoTIFF 1.1, OGC 19-008r4).
MODEL_PIXEL_SCALE, MODEL_TIEPOINT, GEO_KEY_DIRECTORY = 33550, 33922, 34735
GEO_KEYS = [1, 1, 0, 4,            # directory version 1.1.0, four keys, each (id, location 0: inline, count 1, value):
            1024, 0, 1, 2,         # GTModelTypeGeoKey: geographic (latitude, longitude)
            1025, 0, 1, 1,         # GTRasterTypeGeoKey: pixel is area
            2048, 0, 1, 4326,      # GeographicTypeGeoKey: WGS 84
            2054, 0, 1, 9102]      # GeogAngularUnitsGeoKey: degrees


def write_geotiff(path, values, geo):
    """A float32 GeoTIFF, row 0 north: pixel (i, j) is the area of step x step degrees around the sample
    at (west + i step, north - j step)."""
    import tifffile  # only for georeferenced output

    south, west, step = geo
    north = south + step * (values.shape[0] - 1)
    tifffile.imwrite(path, np.ascontiguousarray(values[::-1].astype(np.float32)), extratags=[
        (MODEL_PIXEL_SCALE, "d", 3, (step, step, 0.0), True),
        (MODEL_TIEPOINT, "d", 6, (0.0, 0.0, 0.0, west - step / 2, north + step / 2, 0.0), True),
        (GEO_KEY_DIRECTORY, "H", len(GEO_KEYS), GEO_KEYS, True)])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dem", nargs="+", type=pathlib.Path, help="a DEM file, or SRTM .hgt tiles")
    ap.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("."), help="output folder")
    ap.add_argument("--azimuths", type=int, default=32, help="azimuths of the horizon (default 32)")
    ap.add_argument("--horizon-azimuth", type=float, default=180.0,
                    help="degrees clockwise from north of the horizon written (default 180, south)")
    ap.add_argument("--horizon-scale", type=float, default=30.0, help="degrees shown as white (default 30)")
    ap.add_argument("--max-distance", type=float, default=10000.0,
                    help="metres of terrain seen from each point (default 10 km): the tiles' halo")
    ap.add_argument("--tile", type=int, default=1201, help="samples a side of a task (default 1201)")
    ap.add_argument("--scheduler", help="a dask.distributed scheduler's address (default: this machine)")
    args = ap.parse_args(argv)
    if args.azimuths < 1 or args.tile < 2 or not args.max_distance > 0:
        ap.error("--azimuths must be >= 1, --tile >= 2 and --max-distance > 0")
    for p in args.dem:
        if not p.is_file():
            ap.error(f"{p}: no such file")
    args.output.mkdir(parents=True, exist_ok=True)

    try:
        heights, placement, geo = heights_and_placement(args.dem, args.tile)
        az = np.linspace(0, 2 * np.pi, args.azimuths, endpoint=False)
        one = np.array([math.radians(args.horizon_azimuth)])
        svf = hd.sky_view_factor(heights, az, max_distance=args.max_distance, **placement)
        hz = hd.horizon(heights, one, max_distance=args.max_distance, **placement)[:, :, 0]
        start = time.perf_counter()
        if args.scheduler:
            from dask.distributed import Client, progress

            with Client(args.scheduler) as client:
                futures = client.compute([svf, hz])
                progress(futures)
                svf_values, hz_values = client.gather(futures)
        else:
            from dask.diagnostics import ProgressBar

            # One tile at a time: each one takes every core already (TBB).
            with dask.config.set(scheduler="synchronous"), ProgressBar(minimum=2.0):
                svf_values, hz_values = dask.compute(svf, hz)
    except hfembree.Error as e:
        print(f"sky_view.py: {e}", file=sys.stderr)
        return 1
    seconds = time.perf_counter() - start

    name = f"horizon_{args.horizon_azimuth:g}"
    darkest = math.floor(float(svf_values.min()) * 20) / 20
    write_png(args.output / "sky_view.png", svf_values, min(darkest, 0.95), 1.0)
    write_png(args.output / f"{name}.png", np.degrees(hz_values), 0.0, args.horizon_scale)
    written = ["sky_view.png", f"{name}.png"]
    if geo:
        write_geotiff(args.output / "sky_view.tif", svf_values, geo)
        write_geotiff(args.output / f"{name}.tif", np.degrees(hz_values), geo)
        written += ["sky_view.tif", f"{name}.tif"]
    ny, nx = svf_values.shape
    print(f"{nx} x {ny} samples, {args.azimuths} azimuths, reach {args.max_distance:g} m: {seconds:.1f} s; "
          f"sky-view factor {svf_values.min():.3f}..{svf_values.max():.3f}; wrote {', '.join(written)} "
          f"in {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

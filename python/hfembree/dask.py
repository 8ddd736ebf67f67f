"""hfembree's terrain analyses over a dask array of heights, tile by tile, on any dask scheduler.

    import dask.array as da, hfembree.dask as hd
    from dask.distributed import Client
    client = Client("scheduler:8786")                    # or Client() for the cores of this machine
    heights, placement = hd.srtm_mosaic(["N46E007.hgt", "N46E008.hgt"], voids="interpolate")
    svf = hd.sky_view_factor(heights, azimuths, max_distance=20e3, **placement)   # lazy (ny, nx)
    svf.to_zarr("svf.zarr")                              # written tile by tile, nothing gathered

Each chunk of `heights` is one task: it takes its neighbours' samples out to max_distance (a halo of
ceil(max_distance / dx) + 1 columns and ceil(max_distance / dy) + 1 rows, dask's map_overlap), builds a
Heightfield of its own and runs hfembree.horizon, sky_view_factor or sun_shadow on it, for the chunk's
own samples (window=...): the halo is terrain to look at, not work. Within max_distance the tile holds all
the terrain the walk from any of its samples could see, so its result is the one-machine result to float
rounding (the walk's end at max_distance is placed from the tile's own origin: measured, at most 3e-8 in a
sky-view factor, tests/python/test_dask.py); a sun mask can differ only where the sun is within that of the
horizon. max_distance must therefore be finite; chunks narrower than the halo are widened to it.

Conventions and errors are those of hfembree.horizon and the others; an error in a tile names the tile
(its rows and columns) and is raised where the result is computed.
"""
import functools
import math
import os
import re

import dask
import dask.array as da
import numpy as np

from . import Error, Heightfield, horizon as _horizon, sky_view_factor as _sky_view_factor, sun_shadow as _sun_shadow

__all__ = ["horizon", "sky_view_factor", "sun_shadow", "srtm_mosaic", "halo"]


def halo(max_distance, dx, dy):
    """The (rows, columns) of neighbouring samples a tile needs for terrain up to max_distance away."""
    if not (isinstance(max_distance, (int, float)) and math.isfinite(max_distance) and max_distance > 0):
        raise ValueError(f"max_distance must be a finite distance > 0 for tiles (the halo is that wide), "
                         f"got {max_distance!r}")
    for name, d in (("dx", dx), ("dy", dy)):
        if not (math.isfinite(d) and d != 0):
            raise ValueError(f"{name} must be finite and non-zero, got {d!r}")
    return math.ceil(max_distance / abs(dy)) + 1, math.ceil(max_distance / abs(dx)) + 1


def _at_least(chunks, depth):
    """chunks as they are if none is narrower than depth, else chunks of max(depth, the widest)."""
    if min(chunks) >= depth:
        return chunks
    n, c = sum(chunks), max(depth, max(chunks))
    sizes = [c] * (n // c) or [n]
    rest = n - sum(sizes)
    if rest >= depth:
        sizes.append(rest)
    elif rest:
        sizes[-1] += rest
    return tuple(sizes)


def _heights_array(heights):
    if not isinstance(heights, da.Array):
        raise ValueError(f"heights must be a 2-D dask array, got {type(heights).__name__}")
    if heights.ndim != 2:
        raise ValueError(f"heights must be a 2-D dask array (ny, nx), got {heights.ndim} dimensions")
    return heights.astype(np.float32)


class _Layout:
    """Where each chunk lies: its halo, the chunk sizes and the grid's; plain data, sent with each task."""

    def __init__(self, shape, rows, cols, hy, hx, dx, dy):
        self.shape, self.rows, self.cols, self.hy, self.hx, self.dx, self.dy = shape, rows, cols, hy, hx, dx, dy
        self.row0 = [0] + list(np.cumsum(rows))
        self.col0 = [0] + list(np.cumsum(cols))

    def window(self, bi, bj):
        """The chunk's own samples in its tile, as (i0, j0, nx, ny): the analyses' window."""
        return (self.hx if bj > 0 else 0), (self.hy if bi > 0 else 0), self.cols[bj], self.rows[bi]

    def name(self, bi, bj):
        """The chunk and where its samples (halo included: the Heightfield's i, j) begin in the grid."""
        return (f"tile {bi},{bj} (rows {self.row0[bi]}:{self.row0[bi + 1]}, columns {self.col0[bj]}:"
                f"{self.col0[bj + 1]} of {self.shape[0]} x {self.shape[1]}; with its halo its sample i, j is "
                f"the grid's i + {self.col0[bj] - (self.hx if bj > 0 else 0)}, "
                f"j + {self.row0[bi] - (self.hy if bi > 0 else 0)})")


def _tile(block, analysis, layout, block_id=None):
    """One task: analysis(hf, window) of a chunk with its halo, for the chunk's own samples."""
    bi, bj = block_id[0], block_id[1]
    try:
        # x0 = y0 = 0: the walk is in grid coordinates, so a tile placed anywhere gives the same angles.
        hf = Heightfield(np.ascontiguousarray(block), 0.0, 0.0, layout.dx, layout.dy)
        return analysis(hf, layout.window(bi, bj))
    except ValueError as e:
        raise Error(f"{layout.name(bi, bj)}: {e}") from e


def _tiled(analysis, heights, max_distance, dx, dy, extra_axes, dtype):
    """analysis(hf, window) on every chunk with its halo, as a lazy array of the chunks' results."""
    heights = _heights_array(heights)
    hy, hx = halo(max_distance, dx, dy)
    hy, hx = min(hy, heights.shape[0] - 1), min(hx, heights.shape[1] - 1)
    # A halo wider than a neighbouring chunk would reach past it: chunks are made at least that wide.
    heights = heights.rechunk((_at_least(heights.chunks[0], hy), _at_least(heights.chunks[1], hx)))
    layout = _Layout(heights.shape, heights.chunks[0], heights.chunks[1], hy, hx, dx, dy)
    padded = da.overlap.overlap(heights, depth={0: hy, 1: hx}, boundary="none")
    out_chunks = heights.chunks + tuple((n,) for n in extra_axes)
    return padded.map_blocks(_tile, analysis, layout, dtype=dtype, chunks=out_chunks,
                             new_axis=list(range(2, 2 + len(extra_axes))) if extra_axes else None)


def _azimuths(azimuths):
    a = np.asarray(azimuths, dtype=np.float64)
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"azimuths must be a non-empty 1-D array, got shape {a.shape}")
    return a


# The analyses of one tile, module functions (a task names them; a closure over the extension's functions
# would not pickle), for its own samples only: the halo is terrain, not work.
def _horizon_of(hf, window, azimuths, **kw):
    return _horizon(hf, azimuths, window=window, **kw)


def _sky_view_factor_of(hf, window, azimuths, **kw):
    return _sky_view_factor(hf, azimuths, window=window, **kw)


def _sun_shadow_of(hf, window, azimuth, elevation, **kw):
    return np.moveaxis(_sun_shadow(hf, azimuth, elevation, window=window, **kw), 0, -1)


def _accuracy(accuracy):
    """hfembree's accuracy argument, checked before any task runs (the module checks it again)."""
    try:
        value = float(accuracy)
    except (TypeError, ValueError):
        value = math.nan
    if not 0 <= value <= 0.1:
        raise ValueError(f"accuracy must be in [0, 0.1] radians (0: exact), got {accuracy!r}")
    return value


def horizon(heights, azimuths, *, max_distance, x0=0.0, y0=0.0, dx=1.0, dy=1.0, height=0.0, accuracy=0.0):
    """hfembree.horizon from every sample of a dask array of heights: a lazy float32 dask array (ny, nx,
    len(azimuths)), one chunk of azimuths. x0, y0 place the grid (they do not change an angle). With an
    accuracy > 0 each angle is within it of the exact one, tiled or not, but tiles need not agree with the
    untiled result bit for bit (their hierarchies' blocks lie differently)."""
    del x0, y0
    a = _azimuths(azimuths)
    analysis = functools.partial(_horizon_of, azimuths=a, height=height, max_distance=max_distance,
                                 accuracy=_accuracy(accuracy))
    return _tiled(analysis, heights, max_distance, dx, dy, (a.size,), np.float32)


def sky_view_factor(heights, azimuths, *, max_distance, model="slope-aware", x0=0.0, y0=0.0, dx=1.0, dy=1.0,
                    height=0.0, accuracy=0.0):
    """hfembree.sky_view_factor over a dask array of heights: a lazy float32 dask array (ny, nx); accuracy
    as horizon's."""
    del x0, y0
    a = _azimuths(azimuths)
    analysis = functools.partial(_sky_view_factor_of, azimuths=a, model=model, height=height,
                                 max_distance=max_distance, accuracy=_accuracy(accuracy))
    return _tiled(analysis, heights, max_distance, dx, dy, (), np.float32)


def sun_shadow(heights, azimuth, elevation, *, max_distance, x0=0.0, y0=0.0, dx=1.0, dy=1.0, height=0.0):
    """hfembree.sun_shadow over a dask array of heights: a lazy bool dask array (ny, nx), or (N, ny, nx)
    for a series of sun positions (azimuth and elevation 1-D of length N)."""
    del x0, y0
    series = np.ndim(azimuth) > 0
    az = np.atleast_1d(np.asarray(azimuth, dtype=np.float64))
    el = np.atleast_1d(np.asarray(elevation, dtype=np.float64))
    if az.ndim != 1 or el.shape != az.shape:
        raise ValueError(f"azimuth and elevation must be numbers or 1-D arrays of one length, got shapes "
                         f"{np.shape(azimuth)} and {np.shape(elevation)}")
    analysis = functools.partial(_sun_shadow_of, azimuth=az, elevation=el, height=height, max_distance=max_distance)
    masks = _tiled(analysis, heights, max_distance, dx, dy, (az.size,), bool)
    return da.moveaxis(masks, -1, 0) if series else masks[:, :, 0]


def _tile_heights(path, first_row, first_col, voids, void_fill):
    """One tile's samples for the mosaic. hfembree.load's heights are (ny, nx), row 0 south; the shared
    southern row and western column are the neighbours' (the southern and western tile's samples are kept),
    so a tile gives its rows and columns from 1, but on the mosaic's southern and western edges."""
    from . import load  # hfembree built with its loaders (has_io)

    h = load(path, voids=voids, void_fill=void_fill).heights
    return np.array(h[(0 if first_row else 1):, (0 if first_col else 1):])  # a copy: the Heightfield goes


_TILE_NAME = re.compile(r"^([NS])(\d\d)([EW])(\d\d\d)\.hgt$", re.IGNORECASE)


def srtm_tile_corner(path):
    """The south-west corner of the SRTM tile a path names (N44W072.hgt), as (latitude, longitude) in
    whole degrees, north and east positive; None for a name that is not an SRTM tile's."""
    m = _TILE_NAME.match(os.path.basename(str(path)))
    if not m:
        return None
    return (int(m[2]) * (1 if m[1].upper() == "N" else -1), int(m[4]) * (1 if m[3].upper() == "E" else -1))


def srtm_mosaic(paths, *, voids="error", void_fill=0.0):
    """SRTM tiles (.hgt paths, all of one size, covering a whole rectangle of degrees) as one lazy dask
    array of heights, one chunk a tile, and its placement: (heights, dict(x0, y0, dx, dy)), as
    hfembree.load would place their mosaic (origin at the south-west sample, metres, the east-west spacing
    at the mosaic's central latitude). Row j = y (north up). Adjacent tiles share an edge: the southern
    (then western) tile's samples are kept there. Voids are filled within each tile. Each tile is read by
    the task that needs it; a tile that is missing or not an SRTM tile raises hfembree.Error naming it."""
    tiles = {}
    for p in paths:
        corner = srtm_tile_corner(p)
        if corner is None:
            raise ValueError(f"paths: {p} is not named as an SRTM tile (N44W072.hgt)")
        lat, lon = corner
        if (lat, lon) in tiles:
            raise ValueError(f"paths: {p} and {tiles[(lat, lon)]} are the same tile")
        tiles[(lat, lon)] = str(p)
    if not tiles:
        raise ValueError("paths: no tiles")
    lats = sorted({k[0] for k in tiles})
    lons = sorted({k[1] for k in tiles})
    missing = [(a, b) for a in lats for b in lons if (a, b) not in tiles]
    if missing or lats != list(range(lats[0], lats[-1] + 1)) or lons != list(range(lons[0], lons[-1] + 1)):
        raise ValueError(f"paths: the tiles do not cover a rectangle of degrees (missing: {missing or 'a gap'})")
    side = None
    for p in tiles.values():  # every tile's size first, so that a bad one is told before any work
        try:
            size = os.path.getsize(p)
        except OSError as e:
            raise Error(f"{p}: cannot read: {e.strerror}") from e
        tile_side = {2 * 1201 * 1201: 1201, 2 * 3601 * 3601: 3601}.get(size)
        if tile_side is None:
            raise Error(f"{p}: {size} bytes is not an SRTM tile (1201 x 1201 or 3601 x 3601 int16)")
        if side is not None and tile_side != side[0]:
            raise Error(f"{p}: a tile of {tile_side} x {tile_side} among tiles of {side[0]} ({side[1]})")
        side = side or (tile_side, p)
    side = side[0]

    blocks = []
    for r, lat in enumerate(lats):
        row = []
        for c, lon in enumerate(lons):
            shape = (side - (r > 0), side - (c > 0))
            row.append(da.from_delayed(dask.delayed(_tile_heights)(tiles[(lat, lon)], r == 0, c == 0, voids, void_fill), shape, np.float32))
        blocks.append(row)
    heights = da.block(blocks)
    # hfe::io's SRTM placement (loadSrtmMosaic): metres on a sphere of the mean Earth radius (IUGG).
    arc = (1 if side == 3601 else 3) / 3600.0
    ns = 6371008.8 * math.pi / 180.0 * arc
    centre = (lats[0] + lats[-1] + 1) / 2.0
    placement = dict(x0=0.0, y0=0.0, dx=float(np.float32(ns * math.cos(math.radians(centre)))),
                     dy=float(np.float32(ns)))
    return heights, placement

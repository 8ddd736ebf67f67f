"""hfembree: a terrain heightfield traced by a 2D-DDA Embree user geometry, from numpy.

    import numpy as np, hfembree
    hf = hfembree.Heightfield(heights, x0=0.0, y0=0.0, dx=1.0, dy=1.0)  # heights: (ny, nx), row j = y
    hf = hfembree.load("N44W072.hgt", voids="interpolate")               # any format hfe::io reads
    hits = hf.intersect(origins, directions, tnear=0.0, tfar=np.inf)     # (N, 3) float32 or float64
    hits.t, hits.prim_id, hits.uv, hits.normal, hits.point, hits.point_error, hits.hit
    shadow_origins = hfembree.offset_origins(hits, sun)                  # (N, 3): trace with tnear=0
    blocked = hf.occluded(origins, directions)                           # (N,) bool
    h = hfembree.horizon(hf, azimuths)                 # (ny, nx, len(azimuths)) float32, radians
    svf = hfembree.sky_view_factor(hf, azimuths)        # (ny, nx) float32
    shade = hfembree.sun_shadow(hf, azimuth, elevation)  # (ny, nx) bool

Errors: bad arguments (shape, dtype, NaN, lengths) raise ValueError naming the argument; errors of the
C++ library (hfe::Error: invalid placement, missing or malformed files) raise hfembree.Error, a
subclass of ValueError; an Embree failure raises RuntimeError.
"""
from ._hfembree import (Error, Heightfield, Hits, INVALID_ID, __version__, has_io, horizon, offset_origins,
                        sky_view_factor, sun_shadow)

__all__ = ["Error", "Heightfield", "Hits", "INVALID_ID", "__version__", "has_io", "horizon", "offset_origins",
           "sky_view_factor", "sun_shadow"]

if has_io:
    from ._hfembree import load, load_raw, write_image

    __all__ += ["load", "load_raw", "write_image"]

"""Hits.point, Hits.point_error and offset_origins() against a numpy float64 oracle over the same float32
vertices (brute_force.Grid): every hit's point lies within its bound of the exact barycentric point, every
offset origin lies strictly on its direction's side of the triangle's exact plane, and no shadow or
reflection ray from it finds its own triangle again, while rays from hits.point itself do."""
import numpy as np
import pytest

import brute_force as bf
import hfembree

RAYS = 20000


def _terrain():
    y, x = np.mgrid[0:120, 0:150].astype(np.float64)
    rng = np.random.default_rng(5)
    return 30 * np.sin(x / 9) * np.cos(y / 7) + 8 * np.sin((x + 2 * y) / 5) + rng.normal(0, 1.5, x.shape)


PLACEMENTS = {
    "near": dict(x0=-20.5, y0=3.25, dx=0.5, dy=0.75),
    "far1e6": dict(x0=1e6, y0=1e6, dx=1.0, dy=1.0),
}


@pytest.fixture(scope="module", params=sorted(PLACEMENTS))
def case(request):
    h, p = _terrain(), PLACEMENTS[request.param]
    hf, grid = hfembree.Heightfield(h, **p), bf.Grid(h, **p)
    # From above and around the box to points of its footprint at any height: every incidence.
    rng = np.random.default_rng(11)
    lo, hi = grid.lo, grid.hi
    ext = hi - lo
    o = np.column_stack([rng.uniform(lo[0] - 0.2 * ext[0], hi[0] + 0.2 * ext[0], RAYS),
                         rng.uniform(lo[1] - 0.2 * ext[1], hi[1] + 0.2 * ext[1], RAYS),
                         rng.uniform(lo[2], hi[2] + 0.3 * grid.L, RAYS)])
    target = rng.uniform(lo, hi, (RAYS, 3))
    o32 = o.astype(np.float32)
    d32 = (target - o32).astype(np.float32)
    return hf, grid, o32, d32, hf.intersect(o32, d32)


def _exact_points(grid, hits):
    sel = hits.hit
    prim = hits.prim_id[sel]
    u, v = hits.uv[sel, 0].astype(np.float64), hits.uv[sel, 1].astype(np.float64)
    return (1 - u - v)[:, None] * grid.v0[prim] + u[:, None] * grid.v1[prim] + v[:, None] * grid.v2[prim]


def test_point_within_its_bound(case):
    hf, grid, o, d, hits = case
    sel = hits.hit
    assert sel.mean() > 0.5
    assert hits.point.dtype == np.float32 and hits.point.shape == (RAYS, 3)
    assert hits.point_error.dtype == np.float32 and hits.point_error.shape == (RAYS, 3)
    assert np.isnan(hits.point[~sel]).all() and np.isnan(hits.point_error[~sel]).all()
    err = np.abs(hits.point[sel].astype(np.float64) - _exact_points(grid, hits))
    bound = hits.point_error[sel].astype(np.float64)
    assert (err <= bound).all(), f"worst |err|/bound {np.max(err / bound)}"
    # Not loose: a few ulps of the triangle's coordinates (2u |v0| + 7u (|u e1| + |v e2|) at most), and
    # the error reaches a good part of it.
    prim = hits.prim_id[sel]
    size = np.abs(grid.v0[prim]) + np.abs(grid.v1[prim]) + np.abs(grid.v2[prim])
    assert (bound <= 16 * bf.FLOAT_EPS * size + 1e-30).all()
    assert np.max(err / bound) > 0.1
    # And it is where the ray met the surface, up to the rounding of t (larger for grazing rays).
    along = o[sel].astype(np.float64) + hits.t[sel, None].astype(np.float64) * d[sel].astype(np.float64)
    assert np.median(np.abs(hits.point[sel] - along) / (np.abs(along) + 1)) < 1e-6


def _leaving_directions(grid, d, hits, rng):
    """Per ray, an upward shadow direction anywhere in the sky and the mirror reflection about the normal."""
    n = len(hits)
    z = rng.uniform(0, 1, n)
    phi = rng.uniform(0, 2 * np.pi, n)
    s = np.sqrt(1 - z * z)
    up = np.column_stack([s * np.cos(phi), s * np.sin(phi), z])
    nrm = hits.normal.astype(np.float64)
    dd = d.astype(np.float64)
    reflected = dd - 2 * np.sum(dd * nrm, axis=1, keepdims=True) * nrm
    return {"shadow": up.astype(np.float32), "reflection": reflected.astype(np.float32)}


def test_offset_origins_leave_their_triangle(case):
    hf, grid, o, d, hits = case
    sel = hits.hit
    prim = hits.prim_id[sel]
    for name, w in _leaving_directions(grid, d, hits, np.random.default_rng(12)).items():
        origins = hfembree.offset_origins(hits, w)
        assert origins.dtype == np.float32 and origins.shape == (RAYS, 3)
        assert np.isnan(origins[~sel]).all() and np.isfinite(origins[sel]).all()
        # Strictly on w's side of the exact plane (with respect to the reported normal).
        side = np.sum((origins[sel].astype(np.float64) - grid.v0[prim]) * grid.n[prim], axis=1)
        wside = np.sum(w[sel].astype(np.float64) * hits.normal[sel].astype(np.float64), axis=1)
        assert (np.where(wside < 0, side < 0, side > 0)).all(), name
        again = hf.intersect(origins[sel], w[sel])
        rehits = int(np.sum(again.hit & (again.prim_id == prim)))
        plain = hf.intersect(hits.point[sel], w[sel])
        plain_rehits = int(np.sum(plain.hit & (plain.prim_id == prim)))
        print(f"{name}: {int(sel.sum())} rays, re-hits {rehits} from offset_origins, {plain_rehits} from point")
        assert rehits == 0, name
        assert plain_rehits > 0, name  # without the offset they do: the check above can fail


def test_offset_origins_arguments(case):
    hf, grid, o, d, hits = case
    with pytest.raises(ValueError, match="directions"):
        hfembree.offset_origins(hits, d[:10])
    with pytest.raises(ValueError, match="directions"):
        hfembree.offset_origins(hits, d[:, :2])
    bad = d.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"directions: \[3, 1\] is nan"):
        hfembree.offset_origins(hits, bad)
    assert hfembree.offset_origins(hf.intersect(np.zeros((0, 3)), np.zeros((0, 3))), np.zeros((0, 3))).shape == (0, 3)

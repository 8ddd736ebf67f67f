"""Hits from Python against the double-precision numpy brute force (brute_force.py), on small grids with
placement offsets, for the ray kinds of the C++ agreement tests, through intersect() and occluded()."""
import zlib

import numpy as np
import pytest

import brute_force as bf
import hfembree


def _random17x13():
    rng = np.random.default_rng(17)
    return rng.uniform(-2.0, 3.0, (13, 17)), dict(x0=-3.7, y0=12.25, dx=0.37, dy=0.61)


def _smooth41x35():
    # 40 x 34 cells: enough for the DDA's first block level (8x8-cell blocks, more than two a side).
    y, x = np.mgrid[0:35, 0:41].astype(np.float64)
    rng = np.random.default_rng(41)
    h = 40 * np.sin(x / 6.0) * np.cos(y / 5.0) + 10 * np.sin((x + y) / 3.0) + rng.normal(0, 2, (35, 41))
    return h, dict(x0=1000.5, y0=-250.0, dx=2.5, dy=1.75)


def _cliff23x17():
    # A plateau with a vertical-ish cliff and a single spike: stiff slopes and flat cells.
    h = np.zeros((17, 23))
    h[:, 12:] = 30.0
    h[8, 5] = 25.0
    return h, dict(x0=0.0, y0=0.0, dx=1.0, dy=1.0)


GRIDS = {"random17x13": _random17x13, "smooth41x35": _smooth41x35, "cliff23x17": _cliff23x17}

KINDS = {
    "camera": bf.camera_rays,
    "top_down": bf.top_down_rays,
    "grazing": bf.grazing_rays,
    "random": bf.random_rays,
    "axis_parallel": bf.axis_parallel_rays,
    "vertical": bf.vertical_rays,
    "vertex": bf.vertex_rays,
    "grid_line": bf.grid_line_rays,
    "inside": bf.inside_rays,
    "below_surface": bf.below_surface_rays,
    "segments": bf.segment_rays,
}

RAYS = 500
# Share of rays on which rounding may decide (grazing a border or a segment's end), at most.
MAX_GRAZING = {"grid_line": 0.25, "vertex": 1.0, "vertical": 0.05}
# Kinds that must mostly hit, so that an all-miss answer cannot pass.
MIN_HIT_SHARE = {"camera": 0.3, "top_down": 0.15, "vertex": 0.9}


def _seed(*names):
    return zlib.crc32("/".join(names).encode())


@pytest.fixture(scope="module", params=sorted(GRIDS))
def grid(request):
    heights, placement = GRIDS[request.param]()
    hf = hfembree.Heightfield(heights, **placement)
    return request.param, hf, bf.Grid(hf.heights, **placement)


_ORACLE = {}


def _rays_and_oracle(gname, g, kind):
    """The rays of a kind on a grid and the brute force's answers, computed once for intersect and occluded."""
    key = (gname, kind)
    if key not in _ORACLE:
        rays = KINDS[kind](g, RAYS, seed=_seed(gname, kind))
        _ORACLE[key] = rays, bf.brute_force(g, *rays)
    return _ORACLE[key]


def _check_intersect(name, hf, g, rays, dtype=np.float32, oracle=None):
    o, d, tn, tf = rays
    hits = hf.intersect(o.astype(dtype), d.astype(dtype), tn, tf)
    r = bf.classify_intersect(g, o, d, tn, tf, hits, oracle)
    msg = f"{name}: {r}"
    assert r["mismatch"] == 0, msg
    assert r["uv_bad"] == 0 and r["normal_bad"] == 0 and r["miss_fields_bad"] == 0, msg
    return r


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_intersect_matches_brute_force(grid, kind):
    gname, hf, g = grid
    rays, oracle = _rays_and_oracle(gname, g, kind)
    r = _check_intersect(f"{gname}/{kind}", hf, g, rays, oracle=oracle)
    assert r["grazing"] <= MAX_GRAZING.get(kind, 0.02) * RAYS, r
    assert r["hits"] >= MIN_HIT_SHARE.get(kind, 0.0) * RAYS, r
    assert r["max_rel_dt"] < 1e-4


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_occluded_matches_brute_force(grid, kind):
    gname, hf, g = grid
    (o, d, tn, tf), oracle = _rays_and_oracle(gname, g, kind)
    r = bf.classify_occluded(g, o, d, tn, tf, hf.occluded(o, d, tn, tf), oracle)
    assert r["mismatch"] == 0, f"{gname}/{kind}: {r}"
    assert r["grazing"] <= MAX_GRAZING.get(kind, 0.02) * RAYS, r


def test_shadow_rays(grid):
    gname, hf, g = grid
    primary = bf.camera_rays(g, RAYS, seed=5)
    light = g.centre + np.array([0.3 * g.L, 0.7 * g.L, 0.6 * g.L])
    o, d, tn, tf = bf.shadow_rays(g, primary, light)
    assert len(o) > 0.25 * RAYS
    r = bf.classify_occluded(g, o, d, tn, tf, hf.occluded(o, d, tn, tf))
    assert r["mismatch"] == 0, r
    assert r["grazing"] <= 0.02 * len(o), r
    # Towards a light low on the horizon some of the terrain shadows itself.
    low = g.centre + np.array([2.0 * g.L, 0.0, 0.05 * g.L])
    o, d, tn, tf = bf.shadow_rays(g, primary, low)
    r = bf.classify_occluded(g, o, d, tn, tf, hf.occluded(o, d, tn, tf))
    assert r["mismatch"] == 0, r
    _check_intersect(f"{gname}/shadow-intersect", hf, g, (o, d, tn, tf))


def test_float64_rays_are_traced_as_float32(grid):
    gname, hf, g = grid
    o, d, tn, tf = bf.camera_rays(g, RAYS, seed=9)
    h64 = hf.intersect(o.astype(np.float64), d.astype(np.float64), tn.astype(np.float64), tf.astype(np.float64))
    h32 = hf.intersect(o, d, tn, tf)
    for a, b in ((h64.t, h32.t), (h64.prim_id, h32.prim_id), (h64.uv, h32.uv), (h64.normal, h32.normal)):
        np.testing.assert_array_equal(a, b)
    # Rays given in float64 are compared with the oracle on their float32 rounding.
    o64 = o.astype(np.float64) + 1e-9
    r = bf.classify_intersect(g, o64.astype(np.float32), d, tn, tf, hf.intersect(o64, d, tn, tf))
    assert r["mismatch"] == 0


def test_scalar_and_array_segments_agree(grid):
    gname, hf, g = grid
    o, d, _, _ = bf.random_rays(g, RAYS, seed=3)
    a = hf.intersect(o, d, 0.5, 20.0)
    b = hf.intersect(o, d, np.full(RAYS, 0.5), np.full(RAYS, 20.0, dtype=np.float64))
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.prim_id, b.prim_id)
    r = bf.classify_intersect(g, o, d, 0.5, 20.0, a)
    assert r["mismatch"] == 0, r


def test_empty_segments_find_nothing(grid):
    gname, hf, g = grid
    o, d, _, _ = bf.camera_rays(g, 64, seed=4)
    for tn, tf in ((10.0, 5.0), (0.0, -np.inf), (3.0, 3.0)):
        assert not hf.occluded(o, d, tn, tf).any()
        hits = hf.intersect(o, d, tn, tf)
        assert not hits.hit.any()
        assert (hits.prim_id == hfembree.INVALID_ID).all()


def test_occluded_agrees_with_intersect_hits(grid):
    gname, hf, g = grid
    o, d, tn, tf = bf.segment_rays(g, RAYS, seed=8)
    hits, occ = hf.intersect(o, d, tn, tf), hf.occluded(o, d, tn, tf)
    # The two paths run the same walk; only a candidate exactly at an end could differ.
    assert np.sum(hits.hit != occ) <= 0.01 * RAYS


def test_oracle_detects_a_wrong_surface():
    """The comparison can fail: the library traced over one surface, the oracle over a nudged one."""
    heights, placement = _random17x13()
    hf = hfembree.Heightfield(heights, **placement)
    nudged = heights.copy()
    nudged[6, 8] += 0.5
    g = bf.Grid(nudged, **placement)
    o, d, tn, tf = bf.top_down_rays(g, 2000, seed=1)
    r = bf.classify_intersect(g, o, d, tn, tf, hf.intersect(o, d, tn, tf))
    assert r["mismatch"] > 10, r
    # And a shifted placement (one ulp-scale move of dx is not enough; a visible one is).
    g2 = bf.Grid(heights, **dict(placement, dx=placement["dx"] * 1.01))
    r2 = bf.classify_intersect(g2, o, d, tn, tf, hf.intersect(o, d, tn, tf))
    assert r2["mismatch"] > 10, r2

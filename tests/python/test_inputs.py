"""Arguments are checked like the C++ API's: a ValueError naming the argument, hfe::Error as hfembree.Error,
nothing written on failure; result types and shapes; conversions; threads."""
import threading

import numpy as np
import pytest

import hfembree


def _hf(nx=9, ny=7, **placement):
    rng = np.random.default_rng(1)
    return hfembree.Heightfield(rng.uniform(0, 1, (ny, nx)), **placement)


def _rays(n=32, seed=2):
    rng = np.random.default_rng(seed)
    o = np.column_stack([rng.uniform(1.5, 6.5, n), rng.uniform(1.5, 4.5, n), np.full(n, 5.0)]).astype(np.float32)
    d = np.column_stack([rng.uniform(-0.2, 0.2, n), rng.uniform(-0.2, 0.2, n), -np.ones(n)]).astype(np.float32)
    return o, d


def _raises(exc, *names):
    """pytest.raises whose message must name every given word."""
    class Check:
        def __enter__(self):
            self.ctx = pytest.raises(exc)
            self.info = self.ctx.__enter__()
            return self.info

        def __exit__(self, *a):
            r = self.ctx.__exit__(*a)
            for name in names:
                assert name in str(self.info.value), f"{name!r} not in {str(self.info.value)!r}"
            return r
    return Check()


# ---- the heightfield ----------------------------------------------------------------------------------

def test_error_is_a_value_error():
    assert issubclass(hfembree.Error, ValueError)


@pytest.mark.parametrize("shape", [(10,), (3, 4, 2), (1, 5), (5, 1), (0, 0), ()])
def test_heights_wrong_shape(shape):
    with _raises(ValueError, "heights"):
        hfembree.Heightfield(np.zeros(shape))


@pytest.mark.parametrize("bad", [np.zeros((3, 3), complex), np.full((3, 3), "1.0"), np.zeros((3, 3), bool),
                                 np.array([[1, None], [2, 3]], dtype=object), "abc", [[1, 2], [3]]])
def test_heights_wrong_dtype(bad):
    with _raises(ValueError, "heights"):
        hfembree.Heightfield(bad)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_heights_not_finite_names_the_sample(value):
    h = np.zeros((5, 6))
    h[3, 4] = value
    with _raises(ValueError, "heights", "[3, 4]", "i=4, j=3"):
        hfembree.Heightfield(h)


@pytest.mark.filterwarnings("ignore:overflow encountered in cast:RuntimeWarning")
def test_heights_overflowing_float32():
    h = np.zeros((3, 3))
    h[1, 2] = 1e300
    with _raises(ValueError, "heights", "float32"):
        hfembree.Heightfield(h)


@pytest.mark.parametrize("dtype", [np.int16, np.uint16, np.int32, np.float16, np.float32, np.float64])
def test_heights_dtypes_converted_to_float32(dtype):
    h = (np.arange(12).reshape(3, 4) * 3 - 7).astype(dtype) if dtype != np.uint16 else np.arange(12, dtype=dtype).reshape(3, 4)
    hf = hfembree.Heightfield(h)
    assert hf.heights.dtype == np.float32 and hf.heights.shape == (3, 4)
    np.testing.assert_array_equal(hf.heights, h.astype(np.float32))


def test_heights_are_copied_and_read_only():
    h = np.ones((4, 5), np.float32)
    hf = hfembree.Heightfield(h)
    h[:] = 7
    assert (hf.heights == 1).all()
    with pytest.raises(ValueError):
        hf.heights[0, 0] = 2
    # Non-contiguous and Fortran-ordered input give the same field.
    big = np.random.default_rng(3).uniform(0, 1, (8, 10))
    a = hfembree.Heightfield(np.ascontiguousarray(big[::2, ::2]))
    b = hfembree.Heightfield(big[::2, ::2])
    c = hfembree.Heightfield(np.asfortranarray(big[::2, ::2]))
    np.testing.assert_array_equal(a.heights, b.heights)
    np.testing.assert_array_equal(a.heights, c.heights)


@pytest.mark.parametrize("kw,name", [(dict(dx=0.0), "dx"), (dict(dy=-1.0), "dy"), (dict(dx=np.nan), "dx"),
                                     (dict(x0=np.inf), "x0"), (dict(x0=1e9, dx=1e-6), "resolution")])
def test_placement_errors_are_hfembree_errors(kw, name):
    with _raises(hfembree.Error, name):
        _hf(**kw)


def test_properties():
    hf = _hf(9, 7, x0=10.0, y0=-4.0, dx=0.5, dy=2.0)
    assert (hf.nx, hf.ny) == (9, 7)
    assert (hf.x0, hf.y0, hf.dx, hf.dy) == (10.0, -4.0, 0.5, 2.0)
    assert hf.triangle_count == 2 * 8 * 6
    b = hf.bounds
    assert b.shape == (2, 3)
    np.testing.assert_array_equal(b[0, :2], [10.0, -4.0])
    np.testing.assert_array_equal(b[1, :2], [14.0, 8.0])
    assert b[0, 2] == hf.heights.min() and b[1, 2] == hf.heights.max()
    assert "9x7" in repr(hf)


def test_memory_against_a_triangle_mesh():
    hf = hfembree.Heightfield(np.random.default_rng(4).uniform(0, 50, (200, 300)))
    samples = hf.nx * hf.ny
    assert 4 * samples <= hf.memory_bytes < 20 * samples
    mesh = hf.mesh_memory_bytes()
    assert mesh > 5 * hf.memory_bytes


# ---- rays ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("arg", ["origins", "directions"])
@pytest.mark.parametrize("shape", [(32, 2), (32, 4), (3,), (32, 3, 1), ()])
def test_rays_wrong_shape(arg, shape):
    o, d = _rays()
    kw = {"origins": o, "directions": d, arg: np.zeros(shape, np.float32)}
    for f in (_hf().intersect, _hf().occluded):
        with _raises(ValueError, arg):
            f(**kw)


@pytest.mark.parametrize("arg", ["origins", "directions"])
@pytest.mark.parametrize("bad", [np.zeros((32, 3), complex), np.full((32, 3), "1"), np.zeros((32, 3), bool),
                                 np.zeros((32, 3), object), "rays"])
def test_rays_wrong_dtype(arg, bad):
    o, d = _rays()
    kw = {"origins": o, "directions": d, arg: bad}
    with _raises(ValueError, arg):
        _hf().intersect(**kw)


@pytest.mark.parametrize("arg", ["origins", "directions"])
@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_rays_not_finite_names_the_ray(arg, value):
    o, d = _rays()
    kw = {"origins": o.copy(), "directions": d.copy()}
    kw[arg][17, 1] = value
    for f in (_hf().intersect, _hf().occluded):
        with _raises(ValueError, arg, "[17, 1]"):
            f(**kw)


@pytest.mark.parametrize("arg", ["origins", "directions"])
@pytest.mark.parametrize("value", [1e30, -2e18, 3.0e38])
def test_rays_past_embrees_limit_are_refused(arg, value):
    """Embree asserts on a ray component past 1.844e18 (its debug builds abort the interpreter): refused first."""
    o, d = _rays()
    kw = {"origins": o.copy(), "directions": d.copy()}
    kw[arg][3, 0] = value
    for f in (_hf().intersect, _hf().occluded):
        with _raises(ValueError, arg, "[3, 0]", "1.844e18"):
            f(**kw)
    kw[arg][3, 0] = 1.8e18  # within the limit: traced (a miss, so far away)
    assert not _hf().occluded(**kw)[3]


def test_mismatched_lengths():
    o, d = _rays(32)
    hf = _hf()
    with _raises(ValueError, "directions", "32"):
        hf.intersect(o, d[:31])
    with _raises(ValueError, "tnear", "(32,)"):
        hf.intersect(o, d, tnear=np.zeros(31))
    with _raises(ValueError, "tfar", "(32,)"):
        hf.occluded(o, d, tfar=np.ones(33))
    with _raises(ValueError, "tfar"):
        hf.intersect(o, d, tfar=np.ones((32, 1)))


def test_segment_values():
    o, d = _rays(32)
    hf = _hf()
    with _raises(ValueError, "tnear", ">= 0"):
        hf.intersect(o, d, tnear=-1.0)
    tn = np.zeros(32)
    tn[5] = -0.5
    with _raises(ValueError, "tnear[5]"):
        hf.occluded(o, d, tnear=tn)
    with _raises(ValueError, "tfar", "NaN"):
        hf.intersect(o, d, tfar=np.nan)
    with _raises(ValueError, "tnear"):
        hf.intersect(o, d, tnear=np.zeros(32, complex))


def test_failed_call_writes_nothing():
    """Inputs are never modified, and a bad last ray fails the call before any ray is traced."""
    o, d = _rays(1000)
    o0, d0 = o.copy(), d.copy()
    hf = _hf()
    good = hf.intersect(o, d)
    bad = d.copy()
    bad[-1, 2] = np.nan
    with pytest.raises(ValueError):
        hf.intersect(o, bad)
    np.testing.assert_array_equal(o, o0)
    np.testing.assert_array_equal(d, d0)
    again = hf.intersect(o, d)
    np.testing.assert_array_equal(good.t, again.t)


def test_result_types_and_misses():
    o, d = _rays(40)
    d[:20] *= -1  # upwards from above: misses
    hits = _hf().intersect(o, d)
    assert len(hits) == 40 and "40 rays" in repr(hits)
    assert hits.t.dtype == np.float32 and hits.t.shape == (40,)
    assert hits.prim_id.dtype == np.uint32 and hits.prim_id.shape == (40,)
    assert hits.uv.dtype == np.float32 and hits.uv.shape == (40, 2)
    assert hits.normal.dtype == np.float32 and hits.normal.shape == (40, 3)
    assert hits.hit.dtype == np.bool_
    miss = ~hits.hit
    assert miss[:20].all() and hits.hit[20:].all()
    assert np.isinf(hits.t[miss]).all()
    assert (hits.prim_id[miss] == hfembree.INVALID_ID).all() and hfembree.INVALID_ID == 2**32 - 1
    assert (hits.uv[miss] == 0).all() and (hits.normal[miss] == 0).all()
    np.testing.assert_allclose(np.linalg.norm(hits.normal[~miss], axis=1), 1, rtol=1e-6)
    assert (hits.normal[~miss, 2] > 0).all()  # dx, dy > 0: the geometric normal points up
    occ = _hf().occluded(o, d)
    assert occ.dtype == np.bool_ and occ.shape == (40,)
    np.testing.assert_array_equal(occ, hits.hit)


def test_empty_batch():
    hits = _hf().intersect(np.zeros((0, 3)), np.zeros((0, 3)))
    assert hits.t.shape == (0,) and hits.uv.shape == (0, 2) and hits.normal.shape == (0, 3)
    assert _hf().occluded(np.zeros((0, 3), np.float32), np.zeros((0, 3), np.float32)).shape == (0,)


def test_lists_integers_and_strided_rays():
    hf = _hf()
    a = hf.intersect([[4, 3, 5]], [[0, 0, -1]])
    b = hf.intersect(np.array([[4.0, 3.0, 5.0]]), np.array([[0.0, 0.0, -1.0]], np.float32))
    np.testing.assert_array_equal(a.t, b.t)
    assert a.hit[0]
    o, d = _rays(64)
    both = np.concatenate([o, d], axis=1)  # (N, 6): strided views of origins and directions
    np.testing.assert_array_equal(hf.intersect(both[:, :3], both[:, 3:]).t, hf.intersect(o, d).t)
    np.testing.assert_array_equal(hf.intersect(np.asfortranarray(o), d).prim_id, hf.intersect(o, d).prim_id)


def test_zero_direction_finds_nothing():
    hits = _hf().intersect([[4.0, 3.0, 5.0], [4.0, 3.0, 5.0]], [[0.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    assert not hits.hit[0] and hits.hit[1]


def test_concurrent_calls_from_threads():
    hf = hfembree.Heightfield(np.random.default_rng(6).uniform(0, 20, (120, 150)))
    rng = np.random.default_rng(7)
    n = 50000
    o = np.column_stack([rng.uniform(0, 149, n), rng.uniform(0, 119, n), np.full(n, 30.0)])
    d = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), np.full(n, -0.5)])
    ref = hf.intersect(o, d)
    results = [None] * 4

    def work(k):
        results[k] = hf.intersect(o, d)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r.t, ref.t)
        np.testing.assert_array_equal(r.prim_id, ref.prim_id)

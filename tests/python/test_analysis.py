"""hfembree.horizon, sky_view_factor and sun_shadow from numpy: against an exact numpy oracle (every
crossing of a grid line or diagonal along the azimuth), in the grid's orientation, with the module's
argument checks."""
import numpy as np
import pytest

import hfembree


def _surface(h, X, Y):
    """The triangulated surface (pbrt's split: below the diagonal (i,j)-(i+1,j+1) where fx >= fy) at cell
    coordinates X, Y, each height from the plane through the triangle's three samples."""
    ny, nx = h.shape
    i = np.minimum(np.floor(np.maximum(X, 0)).astype(int), nx - 2)
    j = np.minimum(np.floor(np.maximum(Y, 0)).astype(int), ny - 2)
    fx, fy = X - i, Y - j
    h00, h10, h01, h11 = h[j, i], h[j, i + 1], h[j + 1, i], h[j + 1, i + 1]
    below = fx >= fy
    # Planes through (0,0,h00), (1,0,h10), (1,1,h11) and (0,0,h00), (1,1,h11), (0,1,h01).
    return np.where(below, h00 + fx * (h10 - h00) + fy * (h11 - h10), h00 + fx * (h11 - h01) + fy * (h01 - h00))


def _exact_horizon(h, dx, dy, X, Y, z0, a, reach=np.inf):
    ny, nx = h.shape
    s, c = np.sin(a), np.cos(a)
    ux = 0.0 if abs(s) < 1e-15 else s / dx
    uy = 0.0 if abs(c) < 1e-15 else c / dy
    cand = []
    if ux:
        cand.append((np.arange(nx) - X) / ux)
    if uy:
        cand.append((np.arange(ny) - Y) / uy)
    if ux != uy:
        cand.append((np.arange(-(ny - 1), nx) - (X - Y)) / (ux - uy))
    if np.isfinite(reach):
        cand.append(np.array([reach]))
    d = np.concatenate(cand) if cand else np.array([])
    d = d[(d > 0) & (d <= reach)]
    px, py = X + d * ux, Y + d * uy
    eps = 1e-9
    keep = (px >= -eps) & (px <= nx - 1 + eps) & (py >= -eps) & (py <= ny - 1 + eps)
    d, px, py = d[keep], np.clip(px[keep], 0, nx - 1), np.clip(py[keep], 0, ny - 1)
    if d.size == 0:
        return -np.pi / 2
    return np.arctan(np.max((_surface(h, px, py) - z0) / d))


def _terrain(nx=15, ny=12, seed=3):
    rng = np.random.default_rng(seed)
    h = rng.uniform(0, 40, (ny, nx)).astype(np.float32)
    h[rng.uniform(size=h.shape) < 0.1] += 400  # cliffs
    return h


AZ = np.array([0, np.pi / 2, np.pi, 1.5 * np.pi, 0.3, 2.0, 3.9, 5.5])


@pytest.mark.parametrize("height,reach", [(0.0, np.inf), (5.0, 60.0)])
def test_horizon_is_exact_at_every_sample_and_at_points(height, reach):
    h = _terrain()
    hf = hfembree.Heightfield(h, x0=100.0, y0=-50.0, dx=10.0, dy=7.5)
    got = hfembree.horizon(hf, AZ, height=height, max_distance=reach)
    assert got.shape == (12, 15, len(AZ)) and got.dtype == np.float32
    worst = 0.0
    for j in range(12):
        for i in range(15):
            for k, a in enumerate(AZ):
                exact = _exact_horizon(h, 10.0, 7.5, i, j, h[j, i] + height, a, reach)
                worst = max(worst, abs(got[j, i, k] - exact))
    assert worst < 1e-5
    rng = np.random.default_rng(4)
    pts = np.column_stack([100 + rng.uniform(0, 140, 40), -50 + rng.uniform(0, 82.5, 40)])
    got = hfembree.horizon(hf, AZ, points=pts, height=height, max_distance=reach)
    assert got.shape == (40, len(AZ))
    for n, (x, y) in enumerate(pts):
        X, Y = (x - 100) / 10, (y + 50) / 7.5
        z0 = _surface(h, np.array([X]), np.array([Y]))[0] + height
        for k, a in enumerate(AZ):
            assert abs(got[n, k] - _exact_horizon(h, 10.0, 7.5, X, Y, z0, a, reach)) < 1e-5


def test_an_accuracy_leaves_each_angle_at_most_that_far_below_the_exact_one():
    h = _terrain(40, 33, 5)
    hf = hfembree.Heightfield(h, dx=10.0, dy=7.5)
    for acc in (0.25 * np.pi / 180, 2 * np.pi / 180):
        got = hfembree.horizon(hf, AZ, accuracy=acc)
        for j in range(0, 33, 2):
            for i in range(0, 40, 2):
                for k, a in enumerate(AZ):
                    exact = _exact_horizon(h, 10.0, 7.5, i, j, h[j, i], a)
                    assert exact - acc - 1e-5 <= got[j, i, k] <= exact + 1e-5, (i, j, k)
        svf = hfembree.sky_view_factor(hf, AZ, accuracy=acc)
        exact_svf = hfembree.sky_view_factor(hf, AZ)
        assert np.all(svf >= exact_svf - 1e-6) and np.all(svf <= exact_svf + np.sqrt(5) * acc)


def test_results_follow_the_grid_orientation():
    # A wall along the north edge (the last row, y largest): seen from the south it rises at azimuth 0
    # (north), not at pi (south).
    h = np.zeros((20, 10), np.float32)
    h[-1, :] = 19.0
    hf = hfembree.Heightfield(h)
    hz = hfembree.horizon(hf, [0.0, np.pi])
    assert hz[0, 5, 0] == pytest.approx(np.arctan(19 / 19), abs=1e-6)
    assert hz[0, 5, 1] == pytest.approx(-np.pi / 2)  # on the south edge looking out
    assert hz[5, 5, 1] == pytest.approx(0.0, abs=1e-6)  # flat ground to the south
    shade = hfembree.sun_shadow(hf, 0.0, np.radians(30))  # the sun in the north at 30 degrees
    assert shade.shape == (20, 10) and shade.dtype == np.bool_
    assert shade[0, 5] and not shade[-1, 5]


def test_sky_view_factor_of_a_flat_plane_and_a_valley():
    az = np.linspace(0, 2 * np.pi, 180, endpoint=False) + 0.01
    flat = hfembree.Heightfield(np.full((9, 9), 3.0, np.float32))
    for model in ("slope-aware", "flat"):
        svf = hfembree.sky_view_factor(flat, az, model=model)
        assert svf.shape == (9, 9) and svf.dtype == np.float32
        np.testing.assert_allclose(svf, 1.0, atol=1e-6)
    beta = np.radians(25)
    x = np.arange(41) - 20.0
    valley = hfembree.Heightfield(np.tile(np.tan(beta) * np.abs(x), (21, 1)).astype(np.float32))
    assert hfembree.sky_view_factor(valley, az)[10, 20] == pytest.approx(np.cos(beta), abs=2e-4)


def test_sun_shadow_series_agrees_with_the_horizon():
    h = _terrain(30, 25, 7)
    hf = hfembree.Heightfield(h, dx=5.0, dy=5.0)
    rng = np.random.default_rng(8)
    az = rng.uniform(0, 2 * np.pi, 6)
    el = rng.uniform(0, 0.6, 6)
    shade = hfembree.sun_shadow(hf, az, el)
    assert shade.shape == (6, 25, 30)
    hz = hfembree.horizon(hf, az)
    for k in range(6):
        clear = np.abs(hz[:, :, k] - el[k]) > 1e-6
        np.testing.assert_array_equal(shade[k][clear], (hz[:, :, k] > el[k])[clear])


def test_a_window_gives_the_whole_grids_results_at_its_samples():
    """To double rounding (at a window's edges the walks start from other neighbours' maxima): angles and
    factors to a few float ulps, masks but where the sun is within that of the horizon."""
    hf = hfembree.Heightfield(_terrain(23, 19, 4), dx=3.0, dy=2.0)
    az, el = AZ[:4], np.array([0.1, 0.2, 0.05, 0.3])
    whole = (hfembree.horizon(hf, az, max_distance=20.0), hfembree.sky_view_factor(hf, az, max_distance=20.0),
             hfembree.sun_shadow(hf, az, el, max_distance=20.0), hfembree.sun_shadow(hf, 0.5, 0.1))
    clear = np.moveaxis(np.abs(whole[0] - el) > 1e-6, -1, 0)
    clear_one = np.abs(hfembree.horizon(hf, [0.5])[:, :, 0] - 0.1) > 1e-6
    for i0, j0, nx, ny in ((0, 0, 23, 19), (3, 4, 10, 7), (22, 0, 1, 19)):
        rows, cols = slice(j0, j0 + ny), slice(i0, i0 + nx)
        w = (i0, j0, nx, ny)
        np.testing.assert_allclose(hfembree.horizon(hf, az, max_distance=20.0, window=w), whole[0][rows, cols],
                                   rtol=0, atol=1e-6)
        np.testing.assert_allclose(hfembree.sky_view_factor(hf, az, max_distance=20.0, window=w),
                                   whole[1][rows, cols], rtol=0, atol=1e-6)
        c = clear[:, rows, cols]
        np.testing.assert_array_equal(hfembree.sun_shadow(hf, az, el, max_distance=20.0, window=w)[c],
                                      whole[2][:, rows, cols][c])
        c = clear_one[rows, cols]
        np.testing.assert_array_equal(hfembree.sun_shadow(hf, 0.5, 0.1, window=w)[c], whole[3][rows, cols][c])


def test_bad_arguments_raise_value_errors_naming_them():
    hf = hfembree.Heightfield(_terrain())
    cases = [
        (lambda: hfembree.horizon(hf, []), "azimuths"),
        (lambda: hfembree.horizon(hf, [[0, 1]]), "azimuths"),
        (lambda: hfembree.horizon(hf, [0, np.inf]), "azimuths"),
        (lambda: hfembree.horizon(hf, ["a"]), "azimuths"),
        (lambda: hfembree.horizon(hf, AZ, points=[1, 2]), "points"),
        (lambda: hfembree.horizon(hf, AZ, points=[[0.5, 99]]), "points[0]"),
        (lambda: hfembree.horizon(hf, AZ, points=[[np.nan, 1]]), "points[0]"),
        (lambda: hfembree.horizon(hf, AZ, height=np.nan), "height"),
        (lambda: hfembree.horizon(hf, AZ, max_distance=-1), "max_distance"),
        (lambda: hfembree.horizon(hf, AZ, accuracy=-0.01), "accuracy"),
        (lambda: hfembree.sky_view_factor(hf, AZ, accuracy=np.nan), "accuracy"),
        (lambda: hfembree.sky_view_factor(hf, AZ, model="tilted"), "model"),
        (lambda: hfembree.sun_shadow(hf, [0, 1], [0.1]), "elevation"),
        (lambda: hfembree.sun_shadow(hf, 0.0, 2.0), "elevation"),
        (lambda: hfembree.horizon(hf, AZ, window=(0, 0, 16, 1)), "window"),
        (lambda: hfembree.horizon(hf, AZ, window=(0, 0, 1)), "window"),
        (lambda: hfembree.horizon(hf, AZ, window=(-1, 0, 1, 1)), "window"),
        (lambda: hfembree.horizon(hf, AZ, window="abcd"), "window"),
        (lambda: hfembree.horizon(hf, AZ, points=[[1, 1]], window=(0, 0, 1, 1)), "window"),
        (lambda: hfembree.sky_view_factor(hf, AZ, window=(14, 0, 2, 1)), "window"),
        (lambda: hfembree.sun_shadow(hf, 0.0, 0.1, window=(0, 11, 1, 2)), "window"),
    ]
    for call, name in cases:
        with pytest.raises(ValueError) as info:
            call()
        assert name in str(info.value), (name, str(info.value))

"""examples/python/shadows.py on a real DEM: it runs as a user would run it, writes the PNG, and the mask
agrees with an exact numpy oracle on sampled pixels.

The oracle: along a ray's path over the grid, surface height minus ray height is linear between the
crossings of the grid lines and cell diagonals (pbrt's split), so its maximum over the crossings says
exactly whether the ray passes below the surface."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import hfembree
from test_io import shared_file

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "python" / "shadows.py"
sys.path.insert(0, str(EXAMPLE.parent))
import shadows  # noqa: E402

pytestmark = pytest.mark.skipif(not hfembree.has_io, reason="built without hfembree_io (HFE_BUILD_IO=OFF)")


def surface_minus_ray_max(hf, origin, direction):
    """max over the ray's path inside the grid of surface(x, y) - z(t), t > 0, in double (exact up to
    rounding: the difference is piecewise linear with breaks at the grid lines and the cell diagonals)."""
    o, d = origin.astype(np.float64), direction.astype(np.float64)
    x0, y0, dx, dy = float(hf.x0), float(hf.y0), float(hf.dx), float(hf.dy)
    x1, y1 = x0 + (hf.nx - 1) * dx, y0 + (hf.ny - 1) * dy
    # Exit of the grid's rectangle.
    ts = []
    for c, lo, hi in ((0, x0, x1), (1, y0, y1)):
        if d[c] != 0:
            ts += [(lo - o[c]) / d[c], (hi - o[c]) / d[c]]
    t_exit = min(t for t in ts if t > 0)
    breaks = [np.array([1e-9, t_exit])]
    for c, start, spacing, n in ((0, x0, dx, hf.nx), (1, y0, dy, hf.ny)):
        if d[c] != 0:
            k = np.arange(n)
            breaks.append((start + k * spacing - o[c]) / d[c])
    # Diagonals: (x - x0)/dx - (y - y0)/dy = m, integer m.
    a = d[0] / dx - d[1] / dy
    if a != 0:
        m = np.arange(-hf.ny, hf.nx + 1)
        breaks.append((m - ((o[0] - x0) / dx - (o[1] - y0) / dy)) / a)
    t = np.concatenate(breaks)
    t = t[(t > 0) & (t <= t_exit)]
    p = o[None] + t[:, None] * d[None]
    fx = np.clip((p[:, 0] - x0) / dx, 0, hf.nx - 1)
    fy = np.clip((p[:, 1] - y0) / dy, 0, hf.ny - 1)
    i = np.minimum(np.floor(fx).astype(int), hf.nx - 2)
    j = np.minimum(np.floor(fy).astype(int), hf.ny - 2)
    u, v = fx - i, fy - j
    h = hf.heights
    A, B, C, D = (h[j, i].astype(np.float64), h[j, i + 1].astype(np.float64), h[j + 1, i + 1].astype(np.float64),
                  h[j + 1, i].astype(np.float64))
    s = np.where(u >= v, A + u * (B - A) + v * (C - B), A + u * (C - D) + v * (D - A))
    return float(np.max(s - p[:, 2]))


def test_shadows_example_on_a_real_dem(tmp_path):
    dem = shared_file("dem/N44W072.hgt")
    out = tmp_path / "shadows.png"
    args = [str(dem), "-o", str(out), "--azimuth", "225", "--elevation", "8"]
    run = subprocess.run([sys.executable, str(EXAMPLE)] + args, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "in shadow" in run.stdout
    hf = hfembree.load(dem)
    mask_hf = hfembree.load(out)  # the PNG read back: 0 or 255, row 0 (north) becomes j = ny-1
    assert (mask_hf.nx, mask_hf.ny) == (hf.nx, hf.ny)
    shadow = mask_hf.heights == 0
    assert set(np.unique(mask_hf.heights)) <= {0.0, 255.0}
    assert 0.02 < shadow.mean() < 0.6, shadow.mean()

    # Sampled pixels against the exact oracle, where the oracle's margin is clear of rounding.
    origins, directions, shape = shadows.shadow_rays(hf, 225, 8)
    rng = np.random.default_rng(11)
    picks = rng.choice(origins.shape[0], 300, replace=False)
    checked = {True: 0, False: 0}
    for k in picks:
        margin = surface_minus_ray_max(hf, origins[k], directions[k])
        if abs(margin) < 1e-3:
            continue
        j, i = divmod(int(k), hf.nx)
        assert shadow[j, i] == (margin > 0), (i, j, margin)
        checked[margin > 0] += 1
    assert checked[True] > 10 and checked[False] > 10, checked


def test_shadows_example_shaded_and_subsampled(tmp_path):
    dem = shared_file("dem/topobathy.tif")
    out = tmp_path / "s.png"
    assert shadows.main([str(dem), "-o", str(out), "--step", "2", "--shaded", "--spacing", "30",
                         "--elevation", "20"]) == 0
    img = hfembree.load(out)
    assert (img.nx, img.ny) == (60, 46)
    assert img.heights.min() >= 0 and img.heights.max() <= 255

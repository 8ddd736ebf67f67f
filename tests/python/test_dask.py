"""hfembree.dask on a cluster of two worker processes: tiled results equal the one-machine ones exactly, a
worker killed mid-job costs nothing, a bad tile's error names it, results go to zarr tile by tile, and
SRTM tiles assemble as the mosaic loader's rules say (against numpy reading the files)."""
import os
import time

import numpy as np
import pytest

import hfembree

da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("dask.distributed")
import hfembree.dask as hd  # noqa: E402

AZ = np.linspace(0, 2 * np.pi, 12, endpoint=False) + 0.05
DX, DY = 30.0, 20.0


def _terrain(ny, nx, seed):
    rng = np.random.default_rng(seed)
    h = np.cumsum(rng.normal(size=(ny, nx)), 0) + np.cumsum(rng.normal(size=(ny, nx)), 1)
    h[ny // 3, :] += 40.0  # a cliff across the tiles
    h[: ny // 5, : nx // 4] = 0.0  # a flat sea in a corner
    return (10 * h).astype(np.float32)


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        with distributed.Client(cl) as c:
            yield c


def close(tiled, untiled):
    """Equal to float rounding: a tile places the walk's end at max_distance from its own origin."""
    np.testing.assert_allclose(tiled, untiled, rtol=0, atol=1e-6)


def test_tiled_equals_untiled(client):
    h = _terrain(230, 250, 1)
    hf = hfembree.Heightfield(h, x0=5e5, y0=4e6, dx=DX, dy=DY)
    heights = da.from_array(h, chunks=(60, 70))
    for reach in (150.0, 1500.0):
        kw = dict(max_distance=reach, x0=5e5, y0=4e6, dx=DX, dy=DY)
        close(hd.horizon(heights, AZ, height=2.0, **kw).compute(),
              hfembree.horizon(hf, AZ, height=2.0, max_distance=reach))
        for model in ("slope-aware", "flat"):
            close(hd.sky_view_factor(heights, AZ, model=model, **kw).compute(),
                  hfembree.sky_view_factor(hf, AZ, model=model, max_distance=reach))
        el = np.linspace(0.05, 0.4, AZ.size)
        # Masks equal but where the sun is within rounding of the horizon.
        clear = np.moveaxis(np.abs(hfembree.horizon(hf, AZ, max_distance=reach) - el) > 1e-6, -1, 0)
        shade = hd.sun_shadow(heights, AZ, el, **kw).compute()
        np.testing.assert_array_equal(shade[clear], hfembree.sun_shadow(hf, AZ, el, max_distance=reach)[clear])
        one = hd.sun_shadow(heights, AZ[0], el[0], **kw).compute()
        np.testing.assert_array_equal(one[clear[0]], shade[0][clear[0]])
    # With an accuracy, each tiled angle is within it below the exact one (the tiles' hierarchies differ
    # from the whole grid's, so not bit for bit).
    acc = 0.25 * np.pi / 180
    exact = hfembree.horizon(hf, AZ, max_distance=1500.0)
    loose = hd.horizon(heights, AZ, max_distance=1500.0, dx=DX, dy=DY, accuracy=acc).compute()
    assert np.all(loose <= exact + 1e-6) and np.all(loose >= exact - acc - 1e-6)
    svf = hd.sky_view_factor(heights, AZ, max_distance=1500.0, dx=DX, dy=DY, accuracy=acc).compute()
    svf_exact = hfembree.sky_view_factor(hf, AZ, max_distance=1500.0)
    assert np.all(svf >= svf_exact - 1e-6) and np.all(svf <= svf_exact + np.sqrt(5) * acc)
    # A halo wider than the chunks: they are widened, the result is the same.
    close(hd.horizon(da.from_array(h, chunks=(20, 25)), AZ, max_distance=900.0, dx=DX, dy=DY).compute(),
          hfembree.horizon(hf, AZ, max_distance=900.0))


def test_a_worker_killed_mid_job_is_recomputed(client):
    h = _terrain(360, 320, 2)
    az = np.linspace(0, 2 * np.pi, 32, endpoint=False)
    expected = hfembree.sky_view_factor(hfembree.Heightfield(h, dx=DX, dy=DY), az, max_distance=2000.0)
    pids = client.run(os.getpid)
    future = client.compute(hd.sky_view_factor(da.from_array(h, chunks=(60, 50)), az, max_distance=2000.0,
                                               dx=DX, dy=DY))
    deadline = time.time() + 60
    while not any(client.processing().values()) and time.time() < deadline:
        time.sleep(0.02)
    time.sleep(0.3)
    assert not future.done(), "the job ended before a worker could be killed: make it longer"
    victim = next(iter(pids))
    try:
        client.run(os._exit, 1, workers=[victim])
    except Exception:  # the worker dies before it answers
        pass
    close(future.result(timeout=120), expected)
    assert victim not in client.run(os.getpid) or client.run(os.getpid)[victim] != pids[victim]


def test_a_bad_tile_is_an_error_naming_it(client):
    h = _terrain(120, 140, 3)
    h[90, 120] = np.nan  # inside tile 1,2 and no other tile's halo
    # Halo: 6 rows, 5 columns; the NaN is sample (25, 36) of tile 1,2 as it reads them.
    with pytest.raises(hfembree.Error, match=r"^tile 1,2 \(rows 60:120, columns 100:140 of 120 x 140; with its "
                                             r"halo its sample i, j is the grid's i \+ 95, j \+ 54\): heights: "
                                             r"\[36, 25\] \(sample i=25, j=36\) is nan"):
        hd.horizon(da.from_array(h, chunks=(60, 50)), AZ, max_distance=100.0, dx=DX, dy=DY).compute()
    with pytest.raises(ValueError, match="max_distance must be a finite distance"):
        hd.horizon(da.from_array(h, chunks=(60, 50)), AZ, max_distance=np.inf)
    with pytest.raises(ValueError, match="accuracy must be in"):
        hd.sky_view_factor(da.from_array(h, chunks=(60, 50)), AZ, max_distance=100.0, accuracy=-1.0)
    with pytest.raises(ValueError, match="heights must be a 2-D dask array"):
        hd.sky_view_factor(h, AZ, max_distance=100.0)


def test_results_go_to_zarr_tile_by_tile(client, tmp_path):
    zarr = pytest.importorskip("zarr")
    h = _terrain(150, 160, 4)
    svf = hd.sky_view_factor(da.from_array(h, chunks=(50, 80)), AZ, max_distance=600.0, dx=DX, dy=DY)
    svf.to_zarr(str(tmp_path / "svf.zarr"))
    stored = zarr.open(str(tmp_path / "svf.zarr"), mode="r")
    assert stored.chunks == (50, 80)
    close(stored[:], hfembree.sky_view_factor(hfembree.Heightfield(h, dx=DX, dy=DY), AZ, max_distance=600.0))


def _write_hgt(path, rows_north_first):
    rows_north_first.astype(">i2").tofile(path)


@pytest.mark.skipif(not hfembree.has_io, reason="hfembree built without its loaders")
def test_srtm_tiles_assemble_as_a_mosaic(client, tmp_path):
    rng = np.random.default_rng(5)
    n = 1201
    tiles = {}
    for lat in (44, 45):
        for lon in (-72, -71):
            t = rng.integers(-50, 3000, size=(n, n)).astype(np.int16)
            tiles[(lat, lon)] = t
            _write_hgt(tmp_path / _tile_name(lat, lon), t)
    paths = [tmp_path / _tile_name(lat, lon) for lat, lon in tiles]
    heights, placement = hd.srtm_mosaic(paths)
    assert heights.shape == (2 * n - 1, 2 * n - 1)
    # The oracle: numpy's mosaic, row 0 south, the southern then western tile's sample kept on shared edges.
    m = np.zeros((2 * n - 1, 2 * n - 1), np.float32)
    for (lat, lon), t in sorted(tiles.items(), key=lambda kv: (-kv[0][0], -kv[0][1])):
        r, c = (lat - 44) * (n - 1), (lon + 72) * (n - 1)
        m[r:r + n, c:c + n] = t[::-1, :]
    np.testing.assert_array_equal(heights.compute(), m)
    one, one_placement = hd.srtm_mosaic([paths[0]])
    loaded = hfembree.load(str(paths[0]))
    assert (one_placement["dx"], one_placement["dy"]) == (loaded.dx, loaded.dy)
    np.testing.assert_array_equal(one.compute(), loaded.heights)
    assert placement["dy"] == loaded.dy and placement["dx"] < loaded.dx  # the mosaic's centre is at 45 N

    (tmp_path / "N45W071.hgt").write_bytes(b"\0" * 100)
    with pytest.raises(hfembree.Error, match="N45W071.hgt"):
        hd.srtm_mosaic(paths)
    with pytest.raises(ValueError, match="do not cover a rectangle"):
        hd.srtm_mosaic(paths[:3])
    with pytest.raises(ValueError, match="not named as an SRTM tile"):
        hd.srtm_mosaic([tmp_path / "dem.hgt"])


def test_srtm_tile_corner_reads_the_name():
    # The oracle: the names _tile_name writes, every quadrant and both cases, and names that are no tile's.
    for lat, lon in [(44, -72), (-1, 10), (0, 0), (-56, -180), (59, 179)]:
        assert hd.srtm_tile_corner(_tile_name(lat, lon)) == (lat, lon)
        assert hd.srtm_tile_corner("/some/dir/" + _tile_name(lat, lon).lower()) == (lat, lon)
    for name in ["dem.hgt", "N44W072.tif", "N4W072.hgt", "X44W072.hgt", "N44W072.hgt.zip"]:
        assert hd.srtm_tile_corner(name) is None


def _tile_name(lat, lon):
    return f"{'N' if lat >= 0 else 'S'}{abs(lat):02d}{'E' if lon >= 0 else 'W'}{abs(lon):03d}.hgt"

"""The loaders from Python: real DEMs from ../shared/dem (skipped, naming the path, where absent) read
independently with numpy, raw and image round trips, and the file errors as hfembree.Error."""
import math
import os
import pathlib

import numpy as np
import pytest

import hfembree

pytestmark = pytest.mark.skipif(not hfembree.has_io, reason="built without hfembree_io (HFE_BUILD_IO=OFF)")


def shared_dir():
    for env in ("HFE_SHARED_DIR", "HFE_SHARED_DIR_DEFAULT"):
        if os.environ.get(env):
            return pathlib.Path(os.environ[env])
    return pathlib.Path(__file__).resolve().parents[3] / "shared"


def shared_file(rel):
    p = shared_dir() / rel
    if not p.exists():
        pytest.skip(f"shared data absent: {p} (set HFE_SHARED_DIR to the shared/ folder)")
    return p


def test_srtm_tile_matches_numpy():
    path = shared_file("dem/N44W072.hgt")
    hf = hfembree.load(path)  # a pathlib.Path
    raster = np.fromfile(path, dtype=">i2").reshape(1201, 1201)
    assert (hf.nx, hf.ny) == (1201, 1201)
    # Raster row 0 is north; the heightfield's row j = y, south first.
    np.testing.assert_array_equal(hf.heights, raster[::-1].astype(np.float32))
    arc = 6371008.8 * math.radians(3 / 3600)
    assert hf.dy == pytest.approx(arc, rel=1e-6)
    assert hf.dx == pytest.approx(arc * math.cos(math.radians(44.5)), rel=1e-6)
    assert hf.bounds[0, 2] == 115 and hf.bounds[1, 2] == 1908


def test_srtm_voids():
    path = shared_file("dem/N22W160.hgt")
    with pytest.raises(hfembree.Error, match="void"):
        hfembree.load(str(path))
    hf = hfembree.load(str(path), voids="interpolate")
    raster = np.fromfile(path, dtype=">i2").reshape(1201, 1201)[::-1]
    known = raster != -32768
    np.testing.assert_array_equal(hf.heights[known], raster[known].astype(np.float32))
    filled = hf.heights[~known]
    assert filled.size == 4279 and filled.min() >= raster[known].min() and filled.max() <= raster[known].max()
    hf0 = hfembree.load(str(path), voids="constant", void_fill=-5.0)
    assert (hf0.heights[~known] == -5).all()
    with pytest.raises(ValueError, match="voids"):
        hfembree.load(str(path), voids="fill")


def test_png_dem_with_scale_and_spacing():
    path = shared_file("dem/ps_height_1k.png")
    hf = hfembree.load(path, height_scale=0.1, spacing=160.0)
    assert (hf.nx, hf.ny, hf.dx, hf.dy) == (1025, 1025, 160.0, 160.0)
    assert hf.bounds[1, 2] == pytest.approx(4379.8, abs=0.01)
    # Mt Rainier, the highest sample, at raster column 803, row 529.
    j, i = np.unravel_index(np.argmax(hf.heights), hf.heights.shape)
    assert (i, 1024 - j) == (803, 529)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(hfembree.Error, match="nothere.hgt"):
        hfembree.load(tmp_path / "nothere.hgt")
    bad = tmp_path / "short.hgt"
    bad.write_bytes(b"\0" * 1000)
    with pytest.raises(hfembree.Error, match="short.hgt"):
        hfembree.load(bad)
    with pytest.raises(hfembree.Error):
        hfembree.load(tmp_path / "missing.png")


def test_raw_float32_round_trip(tmp_path):
    raster = np.random.default_rng(2).uniform(-10, 10, (6, 9)).astype("<f4")
    p = tmp_path / "h.raw"
    raster.tofile(p)
    hf = hfembree.load_raw(p, 9, 6, spacing=2.5)
    np.testing.assert_array_equal(hf.heights, raster[::-1])
    assert hf.dx == 2.5 and hf.dy == 2.5
    with pytest.raises(hfembree.Error, match="h.raw"):
        hfembree.load_raw(p, 9, 7)


def test_pbrt_heightfield(tmp_path):
    p = tmp_path / "hf.pbrt"
    p.write_text('Shape "heightfield" "integer nu" [3] "integer nv" [2] "float Pz" [0 1 2 3 4 5]\n')
    hf = hfembree.load(p)
    np.testing.assert_array_equal(hf.heights, [[0, 1, 2], [3, 4, 5]])
    assert (hf.dx, hf.dy) == (0.5, 1.0)  # pbrt's unit square


def test_write_image_round_trip(tmp_path):
    img = (np.arange(7 * 5, dtype=np.uint16).reshape(7, 5) * 1000)
    p = tmp_path / "img.png"
    hfembree.write_image(p, img)
    hf = hfembree.load(p)
    np.testing.assert_array_equal(hf.heights[::-1], img.astype(np.float32))
    mask = np.array([[0, 255, 0], [255, 0, 255]], dtype=np.uint8)
    hfembree.write_image(tmp_path / "mask.png", mask)
    np.testing.assert_array_equal(hfembree.load(tmp_path / "mask.png").heights[::-1], mask)
    rgb = np.zeros((4, 6, 3), np.uint8)
    hfembree.write_image(tmp_path / "rgb.png", rgb)
    assert (tmp_path / "rgb.png").stat().st_size > 0


def test_write_image_errors(tmp_path):
    for bad, word in ((np.zeros(5, np.uint8), "shape"), (np.zeros((3, 3, 5), np.uint8), "channels"),
                      (np.zeros((3, 3), np.int64), "dtype"), (np.zeros((0, 3), np.uint8), "empty")):
        with pytest.raises(ValueError, match=word):
            hfembree.write_image(tmp_path / "x.png", bad)
    target = tmp_path / "nodir" / "x.png"
    with pytest.raises(hfembree.Error):
        hfembree.write_image(target, np.zeros((3, 3), np.uint8))
    assert not target.exists()
    assert not (tmp_path / "x.png").exists()

"""examples/python/sky_view.py as a user runs it: on two SRTM tiles (a mosaic, georeferenced) and on one
PNG DEM (not). Its PNGs must be the one-machine hfembree.sky_view_factor and horizon of the same terrain
(assembled here with numpy from the files), scaled as it says; its TIFFs those values, georeferenced as
GeoTIFFs in the tiles' degrees."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import hfembree

pytest.importorskip("dask.array")
import hfembree.dask as hd  # noqa: E402

pytestmark = pytest.mark.skipif(not hfembree.has_io, reason="built without hfembree_io (HFE_BUILD_IO=OFF)")

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python" / "sky_view.py"


def run(*args):
    out = subprocess.run([sys.executable, str(EXAMPLE), *map(str, args)], capture_output=True, text=True,
                         timeout=600)
    return out.returncode, out.stdout + out.stderr


def darkest(svf):  # the example's black: the lowest value, to 0.05 below, at most 0.95
    return min(np.floor(svf.min() * 20) / 20, 0.95)


def png_equal(png, expected):
    """The 8-bit levels, but for a value on a level's boundary that rounding put on the other side."""
    off = np.abs(png - expected)
    assert off.max() <= 1 and np.count_nonzero(off) <= 1e-4 * off.size, np.count_nonzero(off)


def read(path):
    return np.asarray(hfembree.load(str(path), height_scale=1.0).heights)


def test_sky_view_of_two_srtm_tiles(tmp_path):
    n = 1201
    rng = np.random.default_rng(3)
    west = np.cumsum(rng.integers(-20, 21, size=(n, n)), axis=1).astype(np.int16)  # rows north first
    east = np.cumsum(rng.integers(-20, 21, size=(n, n)), axis=0).astype(np.int16)
    east[:, 0] = west[:, -1]  # the shared column, as real tiles have it
    west.astype(">i2").tofile(tmp_path / "N10E020.hgt")
    east.astype(">i2").tofile(tmp_path / "N10E021.hgt")
    code, text = run(tmp_path / "N10E020.hgt", tmp_path / "N10E021.hgt", "-o", tmp_path / "out", "--azimuths", 4,
                     "--max-distance", 200, "--tile", 800, "--horizon-azimuth", 90, "--horizon-scale", 45)
    assert code == 0, text
    mosaic = np.concatenate([west[::-1], east[::-1, 1:]], axis=1).astype(np.float32)  # row 0 south
    _, placement = hd.srtm_mosaic([tmp_path / "N10E020.hgt", tmp_path / "N10E021.hgt"])
    hf = hfembree.Heightfield(mosaic, **placement)
    az = np.linspace(0, 2 * np.pi, 4, endpoint=False)
    svf = hfembree.sky_view_factor(hf, az, max_distance=200.0)
    hz = np.degrees(hfembree.horizon(hf, np.array([np.pi / 2]), max_distance=200.0)[:, :, 0])
    out = tmp_path / "out"
    # Tiles place the walk's end at max_distance from their own origin: equal to float rounding.
    np.testing.assert_allclose(read(out / "sky_view.tif"), svf, atol=1e-6)  # row 0 south, as it was written
    np.testing.assert_allclose(read(out / "horizon_90.tif"), hz, atol=1e-4)
    black = darkest(svf)
    png_equal(read(out / "sky_view.png"), np.round(255 * np.clip((svf - black) / (1 - black), 0, 1)))
    png_equal(read(out / "horizon_90.png"), np.round(255 * np.clip(hz / 45, 0, 1)))
    # The GeoTIFF keys, as tifffile decodes them: WGS 84 degrees, the north-west pixel's area around 20 E,
    # 11 N, 3 arc seconds a pixel.
    tifffile = pytest.importorskip("tifffile")
    step = 3 / 3600
    for name in ("sky_view.tif", "horizon_90.tif"):
        with tifffile.TiffFile(out / name) as tif:
            geo = tif.pages[0].geotiff_tags
        assert int(geo["GTModelTypeGeoKey"]) == 2 and int(geo["GTRasterTypeGeoKey"]) == 1
        assert int(geo["GeographicTypeGeoKey"]) == 4326 and int(geo["GeogAngularUnitsGeoKey"]) == 9102
        assert list(geo["ModelPixelScale"]) == pytest.approx([step, step, 0])
        assert list(geo["ModelTiepoint"]) == pytest.approx([0, 0, 0, 20 - step / 2, 11 + step / 2, 0])


def test_sky_view_of_a_png_and_bad_input(tmp_path):
    h = (np.add.outer(np.arange(90), np.arange(120)) % 37).astype(np.uint16) * 300
    hfembree.write_image(str(tmp_path / "dem.png"), h)
    code, text = run(tmp_path / "dem.png", "-o", tmp_path / "out", "--azimuths", 8, "--max-distance", 5,
                     "--tile", 40)
    assert code == 0, text
    assert not (tmp_path / "out" / "sky_view.tif").exists()  # no georeferencing, no TIFF
    loaded = hfembree.load(str(tmp_path / "dem.png"))
    svf = hfembree.sky_view_factor(loaded, np.linspace(0, 2 * np.pi, 8, endpoint=False), max_distance=5.0)
    black = darkest(svf)
    png_equal(read(tmp_path / "out" / "sky_view.png"), np.round(255 * np.clip((svf - black) / (1 - black), 0, 1)))
    code, text = run(tmp_path / "missing.hgt")
    assert code != 0 and "missing.hgt: no such file" in text
    (tmp_path / "N00E000.hgt").write_bytes(b"\0" * 10)
    code, text = run(tmp_path / "N00E000.hgt")
    assert code == 1 and "N00E000.hgt: 10 bytes is not an SRTM tile" in text, text

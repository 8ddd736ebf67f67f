"""What `import hfembree` and its loaders load: OpenImageIO only for an image that is neither PNG nor EXR,
through hfembree's plugin, so that the import takes milliseconds; without the plugin such a file is an
error naming its format. Each case runs in a fresh interpreter, whose /proc/self/maps is the oracle."""
import os
import subprocess
import sys

import pytest

import hfembree

pytestmark = pytest.mark.skipif(not hfembree.has_io, reason="built without hfembree_io (HFE_BUILD_IO=OFF)")

PREAMBLE = """
import numpy as np
import hfembree
def oiio_loaded():
    with open('/proc/self/maps') as maps:
        return any('libOpenImageIO' in line for line in maps)
"""


def run(code, **env):
    result = subprocess.run([sys.executable, "-c", PREAMBLE + code], env=dict(os.environ, **env),
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return result.stdout.split()


def test_import_does_not_load_openimageio():
    assert run("print(oiio_loaded())") == ["False"]


def test_png_and_exr_do_not_load_it_and_a_tiff_does(tmp_path):
    out = run(f"""
q = (np.arange(12, dtype=np.uint16).reshape(3, 4) * 5000)
hfembree.write_image('{tmp_path}/a.png', q)
hfembree.write_image('{tmp_path}/a.exr', q.astype(np.float32))
png, exr = hfembree.load('{tmp_path}/a.png'), hfembree.load('{tmp_path}/a.exr')
assert (png.heights == exr.heights).all() and png.heights.max() == 55000
print(oiio_loaded())
hfembree.write_image('{tmp_path}/a.tif', q)
assert (hfembree.load('{tmp_path}/a.tif').heights == png.heights).all()
print(oiio_loaded())
""")
    assert out == ["False", "True"]


def test_without_the_plugin_a_tiff_is_an_error_naming_its_format(tmp_path):
    run(f"hfembree.write_image('{tmp_path}/a.tif', np.ones((3, 4), np.uint16))")
    out = run(f"""
hfembree.write_image('{tmp_path}/a.png', np.ones((3, 4), np.uint16))
assert hfembree.load('{tmp_path}/a.png').nx == 4
try:
    hfembree.load('{tmp_path}/a.tif')
    print('loaded')
except hfembree.Error as e:
    print('TIFF' in str(e) and 'OpenImageIO' in str(e) and 'a.tif' in str(e))
""", HFEMBREE_OIIO_PLUGIN=str(tmp_path / "absent.so"))
    assert out == ["True"]

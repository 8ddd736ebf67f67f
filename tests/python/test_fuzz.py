"""Fuzz target 7: the Python module's checks under hypothesis (python3-hypothesis), the Python twin of
tests/fuzz/fuzz_geometry.cpp. Any heights (NaN, infinities, denormals, 1e38), placement and rays (any
floats, empty segments): a Heightfield is built or refused with ValueError; intersect and occluded either
refuse the rays with ValueError or answer every ray, each hit's t finite and inside its segment, occluded
exactly where intersect hits. Where every value is sane, the answers must also pass the double-precision
oracle (brute_force.py). Derandomized, so that a CI run is repeatable; HFE_FUZZ_EXAMPLES sets the count."""
import os

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis", reason="python3-hypothesis is not installed")
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402
from hypothesis.extra import numpy as hnp  # noqa: E402

import brute_force as bf  # noqa: E402
import hfembree  # noqa: E402

EXAMPLES = int(os.environ.get("HFE_FUZZ_EXAMPLES", "300"))
sane_float = st.floats(-4.0, 4.0, width=32)
wild_float = st.floats(width=32, allow_nan=True, allow_infinity=True, allow_subnormal=True)
TRACED = []  # rays answered by test_any_input_is_refused_or_answered, for its last check


def _heights(elements):
    return hnp.arrays(np.float32, st.tuples(st.integers(2, 9), st.integers(2, 9)), elements=elements)


def _rays(elements):
    return st.integers(1, 8).flatmap(lambda n: st.tuples(
        hnp.arrays(np.float32, (n, 3), elements=elements), hnp.arrays(np.float32, (n, 3), elements=elements),
        hnp.arrays(np.float32, (n,), elements=elements), hnp.arrays(np.float32, (n,), elements=elements)))


def _check_answers(hf, o, d, tn, tf):
    try:
        hits = hf.intersect(o, d, tn, tf)
    except ValueError:
        with pytest.raises(ValueError):
            hf.occluded(o, d, tn, tf)
        return None
    occ = hf.occluded(o, d, tn, tf)
    hit = np.isfinite(hits.t)
    assert np.all(hits.t[hit] >= tn[hit]) and np.all(hits.t[hit] <= tf[hit]), "t outside [tnear, tfar]"
    assert np.all(np.isinf(hits.t[~hit])), "a miss must have t = inf"
    np.testing.assert_array_equal(occ, hit, err_msg="occluded where intersect does not hit, or the reverse")
    return hits


@settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))
@given(st.data())
def test_any_input_is_refused_or_answered(data):
    heights = data.draw(_heights(sane_float))
    placement = data.draw(hnp.arrays(np.float32, (4,), elements=st.floats(0.25, 2.0, width=32)))
    o, d, tn, tf = data.draw(_rays(sane_float))
    tn, tf = np.abs(tn), np.abs(tn) + np.abs(tf)
    # Sane values but for up to two, each replaced by any float32 (NaN, infinities, denormals, 3e38, -0):
    # enough grids are built and rays traced, and every bad value still gets its turn in every place.
    arrays = [heights, placement, o, d, tn, tf]
    for _ in range(data.draw(st.integers(0, 2), label="pokes")):
        a = arrays[data.draw(st.integers(0, len(arrays) - 1), label="array")]
        a.flat[data.draw(st.integers(0, a.size - 1), label="index")] = data.draw(wild_float, label="value")
    x0, y0, dx, dy = (float(v) for v in placement)
    try:
        hf = hfembree.Heightfield(heights, x0=x0, y0=y0, dx=dx, dy=dy)
    except ValueError:
        return
    if _check_answers(hf, o, d, tn, tf) is not None:
        TRACED.append(len(o))


def test_the_fuzzing_traced_rays():
    """The test above must have traced many of its rays, or it proves little (it runs first)."""
    assert sum(TRACED) >= EXAMPLES // 4, sum(TRACED)


@settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))
@pytest.mark.filterwarnings("ignore:divide by zero:RuntimeWarning")  # zero directions in the oracle
@given(_heights(sane_float), _rays(sane_float), st.floats(0.0625, 2.0, width=32))
def test_sane_input_agrees_with_the_brute_force(heights, rays, dx):
    o, d, tn, tf = rays
    o = o + np.float32(2.0) * np.array([0, 0, 1], np.float32)  # most origins above the terrain
    tn, tf = np.abs(tn), np.abs(tn) + np.abs(tf) * np.float32(4)
    hf = hfembree.Heightfield(heights, x0=-1.0, y0=-1.0, dx=float(dx), dy=float(dx))
    hits = _check_answers(hf, o, d, tn, tf)
    assert hits is not None  # every value here is within the module's rules
    g = bf.Grid(heights, -1.0, -1.0, dx, dx)
    r = bf.classify_intersect(g, o, d, tn, tf, hits)
    assert r["mismatch"] == 0, r

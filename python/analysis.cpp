#include "analysis.h"

#include <hfembree/analysis.h>

#include "arguments.h"

#include <cmath>
#include <vector>

namespace hfe::python {
namespace {

// A 1-D array of finite reals (a scalar too, if allowed) as doubles; ValueError naming it otherwise.
std::vector<double> finiteValues(py::handle obj, const std::string& name, bool scalarAllowed,
                                 bool* wasScalar = nullptr) {
  const py::array a = realArray(obj, name);
  if (a.ndim() > 1 || (a.ndim() == 0 && !scalarAllowed))
    argError(name, std::string("expected ") + (scalarAllowed ? "a number or " : "") + "a 1-D array, got shape " +
                       shapeText(a));
  if (wasScalar) *wasScalar = a.ndim() == 0;
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<double> v(d.data(), d.data() + d.size());
  if (v.empty()) argError(name, "must not be empty");
  for (size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      argError(name, "[" + std::to_string(k) + "] is " + std::to_string(v[k]) + ", values must be finite");
  return v;
}

analysis::HorizonOptions options(double height, double maxDistance, double accuracy = 0) {
  if (!std::isfinite(height)) argError("height", "must be finite, got " + std::to_string(height));
  if (!(maxDistance > 0))
    argError("max_distance", "must be > 0 (inf for no limit), got " + std::to_string(maxDistance));
  if (!(accuracy >= 0 && accuracy <= 0.1))
    argError("accuracy", "must be in [0, 0.1] radians (0: exact), got " + std::to_string(accuracy));
  return {height, maxDistance, accuracy};
}

// window: None (every sample) or (i0, j0, nx, ny) of non-negative integers; the library checks it against
// the grid.
analysis::SampleWindow sampleWindow(py::handle window) {
  if (window.is_none()) return {};
  if (!py::isinstance<py::sequence>(window) || py::isinstance<py::str>(window) || py::len(window) != 4)
    argError("window", "expected (i0, j0, nx, ny) of integers");
  uint32_t v[4];
  for (size_t k = 0; k < 4; ++k) {
    const py::object item = py::reinterpret_borrow<py::sequence>(window)[k];
    if (!PyIndex_Check(item.ptr())) argError("window", "expected (i0, j0, nx, ny) of integers");
    const Py_ssize_t x = PyNumber_AsSsize_t(item.ptr(), nullptr);  // clipped, never an overflow error
    if (x < 0 || x > Py_ssize_t(UINT32_MAX))
      argError("window", "values must be in [0, 2^32), got " + std::to_string(x));
    v[k] = uint32_t(x);
  }
  return {v[0], v[1], v[2], v[3]};
}

// The (rows, columns) of a result: the window's, or the grid's for the default.
std::pair<py::ssize_t, py::ssize_t> windowShape(const Heightfield& hf, const analysis::SampleWindow& w) {
  if (w.nx == 0 && w.ny == 0) return {py::ssize_t(hf.ny()), py::ssize_t(hf.nx())};
  return {py::ssize_t(w.ny), py::ssize_t(w.nx)};
}

template <class T>
py::array_t<T> toArray(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* held = new std::vector<T>(std::move(v));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, held->data(), owner);
}

}  // namespace

py::array_t<float> horizon(const Heightfield& hf, py::handle azimuths, py::handle points, double height,
                           double maxDistance, double accuracy, py::handle window) {
  const std::vector<double> az = finiteValues(azimuths, "azimuths", false);
  const analysis::HorizonOptions o = options(height, maxDistance, accuracy);
  const analysis::SampleWindow samples = sampleWindow(window);
  if (points.is_none()) {
    std::vector<float> out;
    {
      py::gil_scoped_release release;
      out = analysis::horizonAtSamples(hf, az, o, samples);
    }
    const auto [rows, cols] = windowShape(hf, samples);
    return toArray(std::move(out), {rows, cols, py::ssize_t(az.size())});
  }
  if (!window.is_none()) argError("window", "is for every sample's horizon, not with points");
  const py::array a = realArray(points, "points");
  if (a.ndim() != 2 || a.shape(1) != 2) argError("points", "expected shape (N, 2) of x, y, got " + shapeText(a));
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<analysis::Point2> pts(size_t(d.shape(0)));
  for (size_t k = 0; k < pts.size(); ++k) pts[k] = {d.data()[2 * k], d.data()[2 * k + 1]};
  std::vector<float> out;
  {
    py::gil_scoped_release release;
    out = analysis::horizon(hf, az, pts, o);
  }
  return toArray(std::move(out), {py::ssize_t(pts.size()), py::ssize_t(az.size())});
}

py::array_t<float> skyViewFactor(const Heightfield& hf, py::handle azimuths, const std::string& model, double height,
                                 double maxDistance, double accuracy, py::handle window) {
  const std::vector<double> az = finiteValues(azimuths, "azimuths", false);
  if (model != "slope-aware" && model != "flat")
    argError("model", "expected 'slope-aware' or 'flat', got '" + model + "'");
  const analysis::HorizonOptions o = options(height, maxDistance, accuracy);
  const analysis::SampleWindow samples = sampleWindow(window);
  std::vector<float> out;
  {
    py::gil_scoped_release release;
    out = analysis::skyViewFactor(
        hf, az, model == "flat" ? analysis::SkyViewModel::Flat : analysis::SkyViewModel::SlopeAware, o, samples);
  }
  const auto [rows, cols] = windowShape(hf, samples);
  return toArray(std::move(out), {rows, cols});
}

py::array sunShadow(const Heightfield& hf, py::handle azimuth, py::handle elevation, double height, double maxDistance,
                    py::handle window) {
  bool scalarAz = false, scalarEl = false;
  const std::vector<double> az = finiteValues(azimuth, "azimuth", true, &scalarAz);
  const std::vector<double> el = finiteValues(elevation, "elevation", true, &scalarEl);
  if (scalarAz != scalarEl || az.size() != el.size())
    argError("elevation", "must match azimuth: both numbers, or both 1-D arrays of one length (azimuth has " +
                              std::to_string(az.size()) + ")");
  for (size_t k = 0; k < el.size(); ++k)
    if (!(std::abs(el[k]) <= M_PI / 2))
      argError("elevation", "[" + std::to_string(k) + "] is " + std::to_string(el[k]) + ", must be in [-pi/2, pi/2]");
  const analysis::HorizonOptions o = options(height, maxDistance);
  const analysis::SampleWindow samples = sampleWindow(window);
  std::vector<uint8_t> out;
  {
    py::gil_scoped_release release;
    out = analysis::sunShadow(hf, az, el, o, samples);
  }
  const auto [rows, cols] = windowShape(hf, samples);
  py::array_t<uint8_t> bytes = toArray(std::move(out), {py::ssize_t(az.size()), rows, cols});
  py::array masks = bytes.attr("view")("bool");
  if (scalarAz) return masks.attr("reshape")(py::make_tuple(rows, cols));
  return masks;
}

}  // namespace hfe::python

// The module's terrain analyses (hfembree.horizon, sky_view_factor, sun_shadow): numpy arguments checked
// and converted, hfembree::analysis run with the GIL released, results as numpy arrays in the grid's
// orientation (row j = y).
#pragma once

#include <hfembree/hfembree.h>

#include <pybind11/numpy.h>

namespace hfe::python {

namespace py = pybind11;

// window: None (every sample) or (i0, j0, nx, ny), the samples taken; ny, nx below are then the window's.
// (ny, nx, len(azimuths)) float32 for every sample, or (len(points), len(azimuths)) for points (N, 2).
py::array_t<float> horizon(const Heightfield& hf, py::handle azimuths, py::handle points, double height,
                           double maxDistance, double accuracy, py::handle window);
// (ny, nx) float32; model "slope-aware" or "flat".
py::array_t<float> skyViewFactor(const Heightfield& hf, py::handle azimuths, const std::string& model, double height,
                                 double maxDistance, double accuracy, py::handle window);
// bool (ny, nx) for a scalar sun position, (N, ny, nx) for arrays of N.
py::array sunShadow(const Heightfield& hf, py::handle azimuth, py::handle elevation, double height, double maxDistance,
                    py::handle window);

}  // namespace hfe::python

// The module's argument checks shared by its parts (module.cpp, analysis.cpp): each failure a ValueError
// naming the argument.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

namespace hfe::python {

namespace py = pybind11;

[[noreturn]] inline void argError(const std::string& name, const std::string& what) {
  throw py::value_error(name + ": " + what);
}

inline std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

inline std::string dtypeText(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// obj as a numpy array of real numbers (any integer or floating dtype), or a ValueError naming it.
inline py::array realArray(py::handle obj, const std::string& name) {
  py::array a = py::array::ensure(obj);
  if (!a) argError(name, "expected an array of numbers, got " + py::repr(obj).cast<std::string>().substr(0, 80));
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    argError(name, "expected a float32 or float64 array (integers are converted too), got dtype " + dtypeText(a));
  return a;
}

}  // namespace hfe::python

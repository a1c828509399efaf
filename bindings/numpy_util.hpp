// Helpers shared by the perception and sim bindings: C-contiguous numpy arrays in, images out.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <vector>

namespace knowbot_bindings {

namespace py = pybind11;

/** A C-contiguous array of T (numpy converts other layouts and dtypes on the way in). */
template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

/** A (h, w) or (h, w, ch) numpy array holding a copy of v. */
template <typename T>
py::array_t<T> image(const std::vector<T>& v, int h, int w, int ch = 1) {
  std::vector<py::ssize_t> shape = {h, w};
  if (ch > 1) shape.push_back(ch);
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

}  // namespace knowbot_bindings

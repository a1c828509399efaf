// Bindings of cpp/tasks: forests of ordered labelled trees, Zaki's format, the frequent subtree miner.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "tasks/forest.hpp"
#include "tasks/miner.hpp"

namespace py = pybind11;
using namespace knowbot::tasks;

namespace {

py::array_t<int> intArray(const std::vector<int>& v) {
  py::array_t<int> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

Forest fromArrays(py::array_t<int, py::array::c_style | py::array::forcecast> labels,
                  py::array_t<int, py::array::c_style | py::array::forcecast> parents,
                  py::array_t<int, py::array::c_style | py::array::forcecast> starts) {
  if (labels.ndim() != 1 || parents.ndim() != 1 || starts.ndim() != 1)
    throw py::value_error("labels, parents and starts must be 1-D arrays");
  if (labels.size() != parents.size()) throw py::value_error("labels and parents must have the same length");
  Forest f;
  f.label.assign(labels.data(), labels.data() + labels.size());
  f.parent.assign(parents.data(), parents.data() + parents.size());
  f.start.assign(starts.data(), starts.data() + starts.size());
  for (int t = 0; t + 1 < static_cast<int>(f.start.size()); ++t) f.ids.push_back(t);
  return f;
}

}  // namespace

void bind_tasks(py::module_& m) {
  static py::exception<FormatError> formatError(m, "FormatError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FormatError& e) {
      formatError(e.what());
    }
  });

  py::class_<Forest>(m, "_Forest")
      .def(py::init<>())
      .def_static("from_arrays", &fromArrays, py::arg("labels"), py::arg("parents"), py::arg("starts"),
                  "labels and parents per node (global indices, -1 for roots), starts: first node of each tree "
                  "plus the node count")
      .def("add_code", &Forest::addCode, py::arg("code"), py::arg("id"))
      .def_property_readonly("trees", &Forest::trees)
      .def_property_readonly("nodes", &Forest::nodes)
      .def_property_readonly("labels", [](const Forest& f) { return intArray(f.label); })
      .def_property_readonly("parents", [](const Forest& f) { return intArray(f.parent); })
      .def_property_readonly("starts", [](const Forest& f) { return intArray(f.start); })
      .def_property_readonly("ids", [](const Forest& f) { return f.ids; })
      .def("code", &codeOf, py::arg("tree"))
      .def("write_zaki", &writeZaki);

  m.def("parse_zaki", &parseZaki, py::arg("text"), py::call_guard<py::gil_scoped_release>(),
        "Zaki's text format -> _Forest; raises FormatError ('line N: ...')");

  m.def(
      "mine",
      [](const Forest& f, int minSupport, bool induced, int maxSize, int64_t maxPatterns, bool trees,
         bool embeddings, int focus, int minSize) {
        MinerParams p;
        p.minSupport = minSupport;
        p.induced = induced;
        p.maxSize = maxSize;
        p.maxPatterns = maxPatterns;
        p.trees = trees;
        p.embeddings = embeddings;
        p.focus = focus;
        p.minSize = minSize;
        MineResult r;
        {
          py::gil_scoped_release release;
          r = mine(f, p);
        }
        py::list out;
        for (const Pattern& pat : r.patterns)
          out.append(py::make_tuple(pat.code, pat.size, pat.support, trees ? py::object(intArray(pat.trees)) : py::none(),
                                    embeddings ? py::object(intArray(pat.embeddings)) : py::none()));
        return py::make_tuple(out, r.truncated);
      },
      py::arg("forest"), py::arg("min_support"), py::arg("induced") = false, py::arg("max_size") = 0,
      py::arg("max_patterns") = 0, py::arg("trees") = false, py::arg("embeddings") = false, py::arg("focus") = -1,
      py::arg("min_size") = 1,
      "-> ([(code, size, support, trees | None, embeddings | None)], truncated)");
}

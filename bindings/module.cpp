// knowbot._core: the C++ core, one submodule per cpp/ module (bindings only, no logic).
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bind_gridmap(py::module_& m);
void bind_petri(py::module_& m);
void bind_tasks(py::module_& m);

PYBIND11_MODULE(_core, m) {
  m.doc() = "knowbot's C++ core (private: use the knowbot package)";
  auto gridmap = m.def_submodule("gridmap", "Semantic Grid Map and Topological Graph (cpp/gridmap)");
  bind_gridmap(gridmap);
  auto petri = m.def_submodule("petri", "Petri net token game, plan hierarchy executor, reachability (cpp/petri)");
  bind_petri(petri);
  auto tasks = m.def_submodule("tasks", "Forests of ordered labelled trees, Zaki's format, frequent subtree mining (cpp/tasks)");
  bind_tasks(tasks);
}

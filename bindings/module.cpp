// knowbot._core: the C++ core, one submodule per cpp/ module (bindings only, no logic).
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bind_gridmap(py::module_& m);
void bind_petri(py::module_& m);
void bind_planning(py::module_& m);
void bind_perception(py::module_& m);
void bind_sim(py::module_& m);
void bind_tasks(py::module_& m);
void bind_speech(py::module_& m);

PYBIND11_MODULE(_core, m) {
  m.doc() = "knowbot's C++ core (private: use the knowbot package)";
  auto gridmap = m.def_submodule("gridmap", "Semantic Grid Map and Topological Graph (cpp/gridmap)");
  bind_gridmap(gridmap);
  auto petri = m.def_submodule("petri", "Petri net token game, plan hierarchy executor, reachability (cpp/petri)");
  bind_petri(petri);
  auto planning = m.def_submodule("planning", "Paths on the occupancy grid with OMPL (cpp/planning)");
  bind_planning(planning);
  auto perception = m.def_submodule("perception", "Laser-pointer tagging on RGB-D frames (cpp/perception)");
  bind_perception(perception);
  auto sim = m.def_submodule("sim", "The simulated RGB-D camera (cpp/sim)");
  bind_sim(sim);
  auto tasks = m.def_submodule("tasks", "Forests of ordered labelled trees, Zaki's format, frequent subtree mining (cpp/tasks)");
  bind_tasks(tasks);
  auto speech = m.def_submodule("speech", "The recogniser's phone loop on precomputed senone scores (cpp/speech)");
  bind_speech(speech);
}

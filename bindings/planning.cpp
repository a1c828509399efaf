// knowbot._core.planning: bindings only (cpp/planning).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "planning/planner.hpp"

namespace py = pybind11;
using namespace knowbot::planning;

void bind_planning(py::module_& m) {
  py::register_exception<PlanningError>(m, "PlanningError", PyExc_ValueError);
  py::class_<Planner>(m, "Planner")
      .def(py::init([](py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> free, double resolution,
                       double origin_x, double origin_y) {
             if (free.ndim() != 2) throw PlanningError("the free mask must be 2-D (rows, columns)");
             Grid g;
             g.height = static_cast<int>(free.shape(0));
             g.width = static_cast<int>(free.shape(1));
             g.resolution = resolution;
             g.origin_x = origin_x;
             g.origin_y = origin_y;
             g.free.assign(free.data(), free.data() + free.size());
             py::gil_scoped_release release;
             return Planner(std::move(g));
           }),
           py::arg("free"), py::arg("resolution"), py::arg("origin_x") = 0.0, py::arg("origin_y") = 0.0)
      .def("clearance", &Planner::clearance, py::arg("x"), py::arg("y"))
      .def(
          "plan",
          [](const Planner& p, double sx, double sy, double gx, double gy, double radius, double time_limit,
             std::uint32_t seed, const std::string& planner) {
            PlanRequest r{sx, sy, gx, gy, radius, time_limit, seed, planner};
            PlanResult res;
            {
              py::gil_scoped_release release;
              res = p.plan(r);
            }
            py::dict d;
            d["solved"] = res.solved;
            d["status"] = res.status;
            d["path"] = res.path;
            d["length"] = res.length;
            d["seconds"] = res.seconds;
            return d;
          },
          py::arg("start_x"), py::arg("start_y"), py::arg("goal_x"), py::arg("goal_y"), py::arg("robot_radius") = 0.25,
          py::arg("time_limit") = 0.5, py::arg("seed") = 1, py::arg("planner") = "rrtconnect");
}

// Bindings of cpp/petri: the net, the token game, the all-instant hierarchy executor, reachability.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "petri/analysis.hpp"
#include "petri/machine.hpp"
#include "petri/net.hpp"

namespace py = pybind11;
using namespace knowbot::petri;

namespace {

std::shared_ptr<Net> makeNet(int places, int transitions,
                             const std::vector<std::tuple<int, int, int64_t, int>>& arcs) {
  std::vector<Arc> a;
  a.reserve(arcs.size());
  for (const auto& t : arcs) a.push_back({std::get<0>(t), std::get<1>(t), std::get<2>(t), std::get<3>(t)});
  return std::make_shared<Net>(places, transitions, a);
}

py::list sparseList(const SparseMarking& m) {
  py::list l;
  for (const auto& e : m) l.append(py::make_tuple(e.first, e.second == kOmega ? -1 : e.second));
  return l;
}

}  // namespace

void bind_petri(py::module_& m) {
  m.attr("INPUT") = static_cast<int>(kInput);
  m.attr("OUTPUT") = static_cast<int>(kOutput);
  m.attr("INHIBITOR") = static_cast<int>(kInhibitor);
  m.attr("GUARD_TRUE") = static_cast<int>(kGuardTrue);
  m.attr("GUARD_FALSE") = static_cast<int>(kGuardFalse);
  m.attr("GUARD_CHILD_FINISHED") = static_cast<int>(kGuardChildFinished);
  m.attr("GUARD_CHILD_FAILED") = static_cast<int>(kGuardChildFailed);
  m.attr("RUNNING") = static_cast<int>(kRunning);
  m.attr("GOAL") = static_cast<int>(kGoal);
  m.attr("FAIL") = static_cast<int>(kFail);
  m.attr("DEAD") = static_cast<int>(kDead);

  py::class_<Net, std::shared_ptr<Net>>(m, "_Net")
      .def(py::init(&makeNet), py::arg("places"), py::arg("transitions"), py::arg("arcs"),
           "arcs: (place, transition, weight, kind) with kind INPUT, OUTPUT or INHIBITOR")
      .def_property_readonly("places", &Net::places)
      .def_property_readonly("transitions", &Net::transitions)
      .def("inputs", &Net::inputs, py::arg("t"))
      .def("outputs", &Net::outputs, py::arg("t"))
      .def("enabled_in", [](const Net& n, const std::vector<int64_t>& mk, int t) {
        if (static_cast<int>(mk.size()) != n.places()) throw py::value_error("marking size differs from the net");
        if (t < 0 || t >= n.transitions()) throw py::index_error("transition out of range");
        return n.enabledIn(mk, t);
      });

  py::class_<TokenGame>(m, "_TokenGame")
      .def(py::init([](std::shared_ptr<Net> net) { return std::make_unique<TokenGame>(std::move(net)); }),
           py::arg("net"))
      .def("reset", &TokenGame::reset, py::arg("marking"))
      .def_property_readonly("marking", &TokenGame::marking)
      .def("tokens", [](const TokenGame& g, int p) {
        if (p < 0 || p >= g.net().places()) throw py::index_error("place out of range");
        return g.tokens(p);
      })
      .def("enabled", [](const TokenGame& g, int t) {
        if (t < 0 || t >= g.net().transitions()) throw py::index_error("transition out of range");
        return g.enabled(t);
      })
      .def("enabled_count", &TokenGame::enabledCount)
      .def("enabled_sorted", &TokenGame::enabledSorted)
      .def("enabled_full_scan", &TokenGame::enabledFullScan)
      .def("fire", &TokenGame::fire, py::arg("t"))
      .def("try_fire", &TokenGame::tryFire, py::arg("t"))
      .def_property_readonly("fired_count", &TokenGame::firedCount)
      .def("set_automatic", [](TokenGame& g, const std::vector<bool>& a) {
        g.setAutomatic(std::vector<char>(a.begin(), a.end()));
      }, py::arg("automatic"))
      .def("begin_step", &TokenGame::beginStep)
      .def("advance", &TokenGame::advance)
      .def_property_readonly("steps", &TokenGame::steps)
      .def("set_logging", &TokenGame::setLogging, py::arg("on"))
      .def("take_log", &TokenGame::takeLog);

  py::class_<Program>(m, "_Program");
  m.def(
      "_program",
      [](std::string name, std::shared_ptr<Net> net, std::vector<int64_t> initial, std::vector<int> child,
         std::vector<int> guard, std::vector<int> guardPlace, std::vector<int> goalPlaces,
         std::vector<int64_t> goalTokens, std::vector<int> failPlaces, std::vector<int64_t> failTokens) {
        Program p;
        p.name = std::move(name);
        p.net = std::move(net);
        p.initial = std::move(initial);
        p.child = std::move(child);
        p.guard = std::move(guard);
        p.guardPlace = std::move(guardPlace);
        p.goalPlaces = std::move(goalPlaces);
        p.goalTokens = std::move(goalTokens);
        p.failPlaces = std::move(failPlaces);
        p.failTokens = std::move(failTokens);
        return p;
      },
      py::arg("name"), py::arg("net"), py::arg("initial"), py::arg("child"), py::arg("guard"),
      py::arg("guard_place"), py::arg("goal_places"), py::arg("goal_tokens"), py::arg("fail_places"),
      py::arg("fail_tokens"));

  py::class_<Machine>(m, "_Machine")
      .def(py::init<std::vector<Program>, int>(), py::arg("programs"), py::arg("root"))
      .def("reset", &Machine::reset)
      .def("step", &Machine::step)
      .def("run", &Machine::run, py::arg("max_steps"), py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("status", &Machine::status)
      .def_property_readonly("steps", &Machine::steps)
      .def_property_readonly("fired", &Machine::fired)
      .def_property_readonly("marking", &Machine::marking)
      .def_property_readonly("instances", &Machine::instances)
      .def("set_logging", &Machine::setLogging, py::arg("on"))
      .def("take_log", &Machine::takeLog);

  m.def(
      "_explore",
      [](const Net& net, const std::vector<int64_t>& initial, int64_t maxStates, double maxSeconds, bool coverability,
         bool keepGraph, int maxDeadlocks, std::vector<int> goalPlaces, std::vector<int> failPlaces) {
        ReachOptions o;
        o.maxStates = maxStates;
        o.maxSeconds = maxSeconds;
        o.coverability = coverability;
        o.keepGraph = keepGraph;
        o.maxDeadlocks = maxDeadlocks;
        o.goalPlaces = std::move(goalPlaces);
        o.failPlaces = std::move(failPlaces);
        ReachResult r;
        {
          py::gil_scoped_release release;
          r = explore(net, initial, o);
        }
        py::dict d;
        d["states"] = r.states;
        d["edges"] = r.edges;
        d["complete"] = r.complete;
        d["stopped"] = r.stopped;
        d["omega"] = r.omega;
        std::vector<int64_t> bounds(r.bounds);
        for (auto& b : bounds)
          if (b == kOmega) b = -1;
        d["bounds"] = bounds;
        d["deadlock_count"] = r.deadlockCount;
        py::list dl;
        for (const auto& s : r.deadlocks) dl.append(sparseList(s));
        d["deadlocks"] = dl;
        d["goal_states"] = r.goalStates;
        d["fail_states"] = r.failStates;
        d["dead_transitions"] = r.deadTransitions;
        std::vector<std::vector<int64_t>> mk(r.markings);
        for (auto& v : mk)
          for (auto& x : v)
            if (x == kOmega) x = -1;
        d["markings"] = mk;
        d["graph"] = r.graph;
        d["seconds"] = r.seconds;
        return d;
      },
      py::arg("net"), py::arg("initial"), py::arg("max_states"), py::arg("max_seconds"), py::arg("coverability"),
      py::arg("keep_graph"), py::arg("max_deadlocks"), py::arg("goal_places"), py::arg("fail_places"));
}

// Bindings of cpp/speech: the phone loop of the recogniser's rejection test on precomputed senone scores.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <string>
#include <vector>

#include "numpy_util.hpp"
#include "speech/phone_loop.hpp"

namespace py = pybind11;
using knowbot_bindings::CArray;
using namespace knowbot::speech;

namespace {

PhoneLoop makeLoop(CArray<int> senones, CArray<float> transitions, int silence, int nSenones, double beam,
                   double phoneBeam, double insertion, double languageWeight, double transitionFloor,
                   double logBase) {
  if (senones.ndim() != 2 || senones.shape(1) != 3)
    throw PhoneLoopError("senones must be a (phones, 3) array, not of shape " + std::to_string(senones.ndim()) +
                         "-D");
  if (transitions.ndim() != 3 || transitions.shape(1) != 3 || transitions.shape(2) != 4)
    throw PhoneLoopError("transitions must be a (phones, 3, 4) array");
  std::vector<std::array<int, 3>> sen(static_cast<size_t>(senones.shape(0)));
  for (size_t p = 0; p < sen.size(); ++p)
    for (int j = 0; j < 3; ++j) sen[p][j] = senones.at(p, j);
  std::vector<std::array<float, 12>> tm(static_cast<size_t>(transitions.shape(0)));
  for (size_t p = 0; p < tm.size(); ++p)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) tm[p][j * 4 + k] = transitions.at(p, j, k);
  PhoneLoopSettings s;
  s.beam = beam;
  s.phoneBeam = phoneBeam;
  s.insertion = insertion;
  s.languageWeight = languageWeight;
  s.transitionFloor = transitionFloor;
  s.logBase = logBase;
  return PhoneLoop(sen, tm, silence, nSenones, s);
}

}  // namespace

void bind_speech(py::module_& m) {
  static py::exception<PhoneLoopError> loopError(m, "PhoneLoopError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const PhoneLoopError& e) {
      loopError(e.what());
    }
  });
  py::class_<PhoneLoop>(m, "PhoneLoop",
                        "pocketsphinx's allphone search (CI phones, no phone LM) on senone scores already "
                        "computed (see cpp/speech/phone_loop.hpp)")
      .def(py::init(&makeLoop), py::arg("senones"), py::arg("transitions"), py::arg("silence"),
           py::arg("n_senones"), py::arg("beam") = 1e-48, py::arg("phone_beam") = 1e-48, py::arg("insertion") = 1.0,
           py::arg("language_weight") = 6.5, py::arg("transition_floor") = 1e-4, py::arg("log_base") = 1.0001)
      .def(
          "decode",
          [](const PhoneLoop& loop, CArray<int16_t> scores) {
            if (scores.ndim() != 2 || scores.shape(1) != loop.senoneCount())
              throw PhoneLoopError("scores must be a (frames, " + std::to_string(loop.senoneCount()) +
                                   ") int16 array");
            std::vector<PhoneSegment> segs;
            int best = 0;
            {
              py::gil_scoped_release release;
              segs = loop.decode(scores.data(), static_cast<int>(scores.shape(0)), &best);
            }
            py::array_t<int> out({static_cast<py::ssize_t>(segs.size()), static_cast<py::ssize_t>(4)});
            auto o = out.mutable_unchecked<2>();
            for (size_t i = 0; i < segs.size(); ++i) {
              o(i, 0) = segs[i].phone;
              o(i, 1) = segs[i].start;
              o(i, 2) = segs[i].end;
              o(i, 3) = segs[i].score;
            }
            return py::make_tuple(out, segs.empty() ? py::object(py::none()) : py::object(py::int_(best)));
          },
          py::arg("scores"),
          "(segments, best score): the best path's phones as rows (CI phone, first frame, last frame, acoustic "
          "score) and its total score (None without frames)")
      .def_property_readonly("phones", &PhoneLoop::phones)
      .def_property_readonly("n_senones", &PhoneLoop::senoneCount)
      .def_property_readonly("insertion_penalty", &PhoneLoop::insertionPenalty)
      .def_property_readonly("beam", &PhoneLoop::beam)
      .def_property_readonly("phone_beam", &PhoneLoop::phoneBeam)
      .def("transition_costs", [](const PhoneLoop& l, int p) {
        if (p < 0 || p >= l.phones()) throw py::index_error("no phone " + std::to_string(p));
        const auto& t = l.transitionCosts(p);
        return std::vector<int>(t.begin(), t.end());
      }, py::arg("phone"), "phone's 3 x 4 transition costs, row-major (255: impossible)");
}

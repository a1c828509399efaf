// Bindings of cpp/perception: numpy in and out, parameters by name, the GIL released in the heavy calls, and
// PerceptionError raised in Python as knowbot.errors.KnowbotError (path and field kept).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "perception/background.hpp"
#include "perception/frame.hpp"
#include "perception/recognition.hpp"
#include "perception/tagger.hpp"

namespace py = pybind11;
using namespace knowbot::perception;

namespace {

template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

/** Runs core code; anything but a PerceptionError or a Python error becomes a PerceptionError. */
template <class F>
auto guard(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const PerceptionError&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const py::error_already_set&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw PerceptionError("out of memory");
  } catch (const std::exception& e) {
    throw PerceptionError(std::string("perception core: ") + e.what());
  }
}

void checkImage(const py::array& a, int channels, const char* name, int h = -1, int w = -1) {
  const bool ok = channels == 1 ? a.ndim() == 2 : (a.ndim() == 3 && a.shape(2) == channels);
  if (!ok || a.shape(0) == 0 || a.shape(1) == 0)
    throw py::value_error(std::string(name) + ": expected shape (height, width" + (channels == 1 ? "" : ", " + std::to_string(channels)) + ")");
  if (h >= 0 && (a.shape(0) != h || a.shape(1) != w))
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(h) + ", " + std::to_string(w) + ", ...)");
}

Frame frameFrom(const CArray<uint8_t>& rgb, const CArray<float>& xyz) {
  checkImage(rgb, 3, "rgb");
  checkImage(xyz, 3, "xyz", static_cast<int>(rgb.shape(0)), static_cast<int>(rgb.shape(1)));
  Frame f;
  f.height = static_cast<int>(rgb.shape(0));
  f.width = static_cast<int>(rgb.shape(1));
  f.rgb.assign(rgb.data(), rgb.data() + rgb.size());
  f.xyz.assign(xyz.data(), xyz.data() + xyz.size());
  return f;
}

std::vector<uint8_t> maskFrom(const py::object& o, int h, int w, const char* name) {
  if (o.is_none()) return {};
  CArray<uint8_t> a = CArray<uint8_t>::ensure(o);
  if (!a) throw py::value_error(std::string(name) + ": expected a uint8 array");
  checkImage(a, 1, name, h, w);
  return std::vector<uint8_t>(a.data(), a.data() + a.size());
}

std::vector<uint8_t> backgroundFrom(const py::object& o, int h, int w) {
  if (o.is_none()) return {};
  CArray<uint8_t> a = CArray<uint8_t>::ensure(o);
  if (!a) throw py::value_error("background: expected a uint8 array");
  checkImage(a, 3, "background", h, w);
  return std::vector<uint8_t>(a.data(), a.data() + a.size());
}

template <typename T>
py::array_t<T> image(const std::vector<T>& v, int h, int w, int ch = 1) {
  std::vector<py::ssize_t> shape = {h, w};
  if (ch > 1) shape.push_back(ch);
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

Eigen::Isometry3d isometryFrom(const py::object& o) {
  if (o.is_none()) return opticalToRobot();
  CArray<double> a = CArray<double>::ensure(o);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) throw py::value_error("extrinsics: expected a 4 x 4 matrix");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = a.at(r, c);
  Eigen::Isometry3d T;
  T.matrix() = M;
  return T;
}

Pose2D poseFrom(const std::vector<double>& v) {
  if (v.size() != 3) throw py::value_error("pose: expected (x, y, theta)");
  return {v[0], v[1], v[2]};
}

// ---- parameters by name ------------------------------------------------------------------------------
using Setter = std::function<void(const py::handle&)>;
using Getter = std::function<py::object()>;
struct ParamTable {
  std::map<std::string, std::pair<Setter, Getter>> entries;
  template <typename T>
  void add(const std::string& name, T& ref) {
    entries[name] = {[&ref](const py::handle& v) { ref = v.cast<T>(); }, [&ref]() { return py::cast(ref); }};
  }
};

ParamTable tagTable(TagParams& p) {
  ParamTable t;
  DotParams& d = p.dot;
  t.add("dot.red", d.red);
  t.add("dot.green", d.green);
  t.add("dot.red_hue_low", d.red_hue_low);
  t.add("dot.red_hue_high", d.red_hue_high);
  t.add("dot.green_hue_low", d.green_hue_low);
  t.add("dot.green_hue_high", d.green_hue_high);
  t.add("dot.core_value", d.core_value);
  t.add("dot.core_saturation", d.core_saturation);
  t.add("dot.core_tint", d.core_tint);
  t.add("dot.halo_saturation", d.halo_saturation);
  t.add("dot.halo_value", d.halo_value);
  t.add("dot.min_contrast", d.min_contrast);
  t.add("dot.halo_gain", d.halo_gain);
  t.add("dot.band_ratio", d.band_ratio);
  t.add("dot.min_area", d.min_area);
  t.add("dot.max_area", d.max_area);
  t.add("dot.max_elongation", d.max_elongation);
  t.add("dot.max_height", d.max_height);
  t.add("dot.max_range", d.max_range);
  t.add("dot.depth_search", d.depth_search);
  t.add("dot.ring", d.ring);
  SegmentParams& s = p.segment;
  t.add("planes.max_planes", s.planes.max_planes);
  t.add("planes.distance", s.planes.distance);
  t.add("planes.min_fraction", s.planes.min_fraction);
  t.add("planes.iterations", s.planes.iterations);
  t.add("planes.stride", s.planes.stride);
  t.add("planes.normal_agreement", s.planes.normal_agreement);
  t.add("planes.normal_angle", s.planes.normal_angle);
  t.add("planes.normal_step", s.planes.normal_step);
  t.add("segment.seed_radius", s.seed_radius);
  t.add("segment.smooth_max_radius", s.smooth_max_radius);
  t.add("segment.smooth_target", s.smooth_target);
  t.add("segment.jump_abs", s.jump_abs);
  t.add("segment.jump_rel", s.jump_rel);
  t.add("segment.normal_step", s.normal_step);
  t.add("segment.crease_step", s.crease_step);
  t.add("segment.concave_tolerance", s.concave_tolerance);
  t.add("segment.plane_normal_angle", s.plane_normal_angle);
  t.add("segment.tangent_window", s.tangent_window);
  t.add("segment.tangent_max_pixels", s.tangent_max_pixels);
  t.add("segment.same_face_angle", s.same_face_angle);
  t.add("segment.behind_margin", s.behind_margin);
  t.add("segment.max_object_size", s.max_object_size);
  t.add("segment.min_points", s.min_points);
  t.add("segment.structure_plane_fraction", s.structure_plane_fraction);
  MeasureParams& m = p.measure;
  t.add("measure.trim", m.trim);
  t.add("measure.vertical_normal", m.vertical_normal);
  t.add("measure.support_gap", m.support_gap);
  t.add("measure.dot_exclusion", m.dot_exclusion);
  t.add("measure.front_only", m.front_only);
  t.add("measure.max_assumed_depth", m.max_assumed_depth);
  t.add("measure.cylinder_rms", m.cylinder_rms);
  t.add("measure.cylinder_min_arc", m.cylinder_min_arc);
  t.add("measure.cylinder_width_error", m.cylinder_width_error);
  t.add("measure.view_resolution", m.view_resolution);
  t.add("measure.view_border", m.view_border);
  t.add("fx", p.fx);
  return t;
}

TagParams tagParamsFrom(const py::dict& d) {
  TagParams p;
  ParamTable t = tagTable(p);
  for (auto item : d) {
    const std::string key = item.first.cast<std::string>();
    auto it = t.entries.find(key);
    if (it == t.entries.end()) {
      std::string names;
      for (const auto& kv : t.entries) names += (names.empty() ? "" : ", ") + kv.first;
      throw PerceptionError("unknown parameter '" + key + "'; known: " + names, "", "params");
    }
    try {
      it->second.first(item.second);
    } catch (const py::cast_error&) {
      throw PerceptionError("parameter '" + key + "' has the wrong type", "", "params");
    }
  }
  return p;
}

BackgroundParams backgroundParamsFrom(const py::dict& d) {
  BackgroundParams p;
  std::map<std::string, Setter> set = {
      {"max_modes", [&](const py::handle& v) { p.max_modes = v.cast<int>(); }},
      {"mode_tolerance", [&](const py::handle& v) { p.mode_tolerance = v.cast<int>(); }},
      {"min_mode_fraction", [&](const py::handle& v) { p.min_mode_fraction = v.cast<double>(); }},
      {"match_tolerance", [&](const py::handle& v) { p.match_tolerance = v.cast<int>(); }},
      {"min_frames", [&](const py::handle& v) { p.min_frames = v.cast<int>(); }},
      {"max_translation", [&](const py::handle& v) { p.max_translation = v.cast<double>(); }},
      {"max_rotation", [&](const py::handle& v) { p.max_rotation = v.cast<double>(); }},
      {"stable_fraction", [&](const py::handle& v) { p.stable_fraction = v.cast<double>(); }},
      {"max_unstable", [&](const py::handle& v) { p.max_unstable = v.cast<double>(); }},
      {"max_image_shift", [&](const py::handle& v) { p.max_image_shift = v.cast<double>(); }},
      {"neighbourhood", [&](const py::handle& v) { p.neighbourhood = v.cast<int>(); }},
  };
  for (auto item : d) {
    const std::string key = item.first.cast<std::string>();
    auto it = set.find(key);
    if (it == set.end()) {
      std::string names;
      for (const auto& kv : set) names += (names.empty() ? "" : ", ") + kv.first;
      throw PerceptionError("unknown background parameter '" + key + "'; known: " + names, "", "params");
    }
    try {
      it->second(item.second);
    } catch (const py::cast_error&) {
      throw PerceptionError("background parameter '" + key + "' has the wrong type", "", "params");
    }
  }
  return p;
}

// ---- results as dicts --------------------------------------------------------------------------------
py::dict candidateDict(const DotCandidate& c) {
  py::dict d;
  d["row"] = c.row;
  d["col"] = c.col;
  d["area"] = c.area;
  d["colour"] = c.colour;
  d["contrast"] = c.contrast;
  d["score"] = c.score;
  d["has_depth"] = c.has_depth;
  d["range"] = c.has_depth ? py::cast(c.range) : py::none();
  d["height"] = c.has_depth ? py::cast(c.height) : py::none();
  return d;
}

py::dict dotsDict(const DotResult& r) {
  py::dict d;
  d["outcome"] = outcomeName(r.outcome);
  py::list cands, rej;
  for (const auto& c : r.candidates) cands.append(candidateDict(c));
  for (size_t k = 0; k < r.rejected.size() && k < 32; ++k) {
    py::dict x = candidateDict(r.rejected[k].first);
    x["reason"] = r.rejected[k].second;
    rej.append(x);
  }
  d["candidates"] = cands;
  d["rejected"] = rej;
  d["rejected_total"] = r.rejected.size();
  return d;
}

py::list planesList(const PlaneSet& ps, const std::vector<int>& roles) {
  static const char* names[3] = {"discarded", "holds_dot", "kept"};
  py::list l;
  for (size_t q = 0; q < ps.planes.size(); ++q) {
    py::dict d;
    const auto& p = ps.planes[q];
    d["normal"] = std::vector<double>{p.normal.x(), p.normal.y(), p.normal.z()};
    d["d"] = p.d;
    d["inliers"] = p.inliers;
    if (q < roles.size()) d["role"] = names[roles[q]];
    l.append(d);
  }
  return l;
}

py::dict segmentDict(const SegmentResult& s, int h, int w) {
  py::dict d;
  d["outcome"] = outcomeName(s.outcome);
  d["message"] = s.message;
  d["mask"] = image(s.mask, h, w);
  d["points"] = s.points;
  d["seed"] = s.seed_index >= 0 ? py::cast(std::vector<int>{s.seed_index / w, s.seed_index % w}) : py::none();
  d["seed_point"] = std::vector<double>{s.seed_point.x(), s.seed_point.y(), s.seed_point.z()};
  d["planes"] = planesList(s.planes, s.plane_role);
  d["seed_plane"] = s.seed_plane;
  d["tangent_normal"] = std::vector<double>{s.tangent.normal.x(), s.tangent.normal.y(), s.tangent.normal.z()};
  d["borders"] = s.borders;
  d["depth_noise"] = s.depth_noise;
  return d;
}

py::dict measuresDict(const ObjectMeasures& m) {
  py::dict d;
  d["width"] = m.width;
  d["height"] = m.height;
  d["depth"] = m.depth;
  d["visible_depth"] = m.visible_depth;
  d["depth_observed"] = m.depth_observed;
  d["shape"] = m.shape;
  d["theta"] = m.theta;
  d["theta_source"] = m.theta_source;
  d["centre"] = std::vector<double>{m.centre.x(), m.centre.y(), m.centre.z()};
  d["normal"] = std::vector<double>{m.normal.x(), m.normal.y(), m.normal.z()};
  d["dot"] = std::vector<double>{m.dot.x(), m.dot.y(), m.dot.z()};
  d["on_support"] = m.on_support;
  d["colour"] = m.colour;
  d["colour_share"] = m.colour_share;
  py::dict hist;
  for (int q = 0; q < 10; ++q) hist[colourNames()[q]] = m.colour_histogram[q];
  d["colour_histogram"] = hist;
  d["points"] = m.points;
  return d;
}

py::dict viewDict(const NormalisedView& v) {
  py::dict d;
  d["rgb"] = v.width > 0 ? py::object(image(v.rgb, v.height, v.width, 3)) : py::object(py::array_t<uint8_t>(std::vector<py::ssize_t>{0, 0, 3}));
  d["mask"] = v.width > 0 ? py::object(image(v.mask, v.height, v.width)) : py::object(py::array_t<uint8_t>(std::vector<py::ssize_t>{0, 0}));
  d["resolution"] = v.resolution;
  return d;
}

NormalisedView viewFrom(const CArray<uint8_t>& rgb, const py::object& mask, double resolution) {
  NormalisedView v;
  if (rgb.size() == 0) return v;
  checkImage(rgb, 3, "view");
  v.height = static_cast<int>(rgb.shape(0));
  v.width = static_cast<int>(rgb.shape(1));
  v.rgb.assign(rgb.data(), rgb.data() + rgb.size());
  v.mask = maskFrom(mask, v.height, v.width, "view mask");
  v.resolution = resolution;
  return v;
}

}  // namespace

void bind_perception(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const PerceptionError& e) {
      try {
        py::object cls = py::module_::import("knowbot.errors").attr("KnowbotError");
        py::object path = e.path().empty() ? py::object(py::none()) : py::object(py::str(e.path()));
        py::object field = e.field().empty() ? py::object(py::none()) : py::object(py::str(e.field()));
        py::object inst = cls(e.problem(), py::arg("path") = path, py::arg("field") = field);
        PyErr_SetObject(cls.ptr(), inst.ptr());
      } catch (py::error_already_set&) {
        PyErr_SetString(PyExc_RuntimeError, e.what());
      }
    }
  });

  m.def(
      "read_pcd",
      [](const std::string& path) {
        Cloud c;
        {
          py::gil_scoped_release nogil;
          c = guard([&] { return readPcd(path); });
        }
        py::dict d;
        const py::ssize_t n = static_cast<py::ssize_t>(c.width) * c.height;
        d["width"] = c.width;
        d["height"] = c.height;
        d["fields"] = c.fields;
        d["encoding"] = c.encoding;
        py::array_t<float> xyz({n, py::ssize_t(3)});
        std::copy(c.xyz.begin(), c.xyz.end(), xyz.mutable_data());
        d["xyz"] = xyz;
        if (!c.rgb.empty()) {
          py::array_t<uint8_t> rgb({n, py::ssize_t(3)});
          std::copy(c.rgb.begin(), c.rgb.end(), rgb.mutable_data());
          d["rgb"] = rgb;
        } else {
          d["rgb"] = py::none();
        }
        if (!c.label.empty()) {
          py::array_t<uint32_t> lab(n);
          std::copy(c.label.begin(), c.label.end(), lab.mutable_data());
          d["label"] = lab;
        } else {
          d["label"] = py::none();
        }
        return d;
      },
      py::arg("path"),
      "Reads a PCD file (PCL's reader, guarded): dict(width, height, fields, encoding, xyz (n, 3) float32,\n"
      "rgb (n, 3) uint8 or None, label (n,) uint32 or None), points in row-major order.");

  m.def(
      "write_pcd",
      [](const std::string& path, const CArray<float>& xyz, int width, int height, const py::object& rgb,
         const py::object& label, const std::string& encoding) {
        Cloud c;
        c.width = width;
        c.height = height;
        const size_t n = static_cast<size_t>(width) * height;
        if (xyz.size() != py::ssize_t(3 * n)) throw py::value_error("xyz: expected width x height x 3 values");
        c.xyz.assign(xyz.data(), xyz.data() + xyz.size());
        if (!rgb.is_none()) {
          CArray<uint8_t> a = CArray<uint8_t>::ensure(rgb);
          if (!a || a.size() != py::ssize_t(3 * n)) throw py::value_error("rgb: expected width x height x 3 uint8 values");
          c.rgb.assign(a.data(), a.data() + a.size());
        }
        if (!label.is_none()) {
          CArray<uint32_t> a = CArray<uint32_t>::ensure(label);
          if (!a || a.size() != py::ssize_t(n)) throw py::value_error("label: expected width x height values");
          c.label.assign(a.data(), a.data() + a.size());
        }
        py::gil_scoped_release nogil;
        guard([&] { writePcd(path, c, encoding); return 0; });
      },
      py::arg("path"), py::arg("xyz"), py::arg("width"), py::arg("height"), py::arg("rgb") = py::none(),
      py::arg("label") = py::none(), py::arg("encoding") = "binary_compressed",
      "Writes a PCD file with fields x y z [rgba] [label]; encoding ascii, binary or binary_compressed.");

  m.def(
      "depth_to_xyz",
      [](const CArray<float>& depth, double fx, double fy, double cx, double cy) {
        checkImage(depth, 1, "depth");
        const int h = static_cast<int>(depth.shape(0)), w = static_cast<int>(depth.shape(1));
        std::vector<float> d(depth.data(), depth.data() + depth.size());
        std::vector<uint8_t> rgb(size_t(3) * w * h, 0);
        Frame f;
        {
          py::gil_scoped_release nogil;
          f = guard([&] { return frameFromDepth(rgb, w, h, d, Intrinsics{fx, fy, cx, cy}); });
        }
        return image(f.xyz, h, w, 3);
      },
      py::arg("depth"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
      "Back-projects a depth image (metres; 0 or NaN = missing) to (h, w, 3) optical-frame points (NaN = missing).");

  m.def(
      "organise",
      [](const CArray<float>& xyz, const py::object& rgb, const py::object& label, double fx, double fy, double cx,
         double cy, int width, int height) {
        if (xyz.ndim() != 2 || xyz.shape(1) != 3) throw py::value_error("xyz: expected shape (n, 3)");
        Cloud c;
        c.width = static_cast<int>(xyz.shape(0));
        c.height = 1;
        c.xyz.assign(xyz.data(), xyz.data() + xyz.size());
        if (!rgb.is_none()) {
          CArray<uint8_t> a = CArray<uint8_t>::ensure(rgb);
          if (!a || a.size() != xyz.size()) throw py::value_error("rgb: expected shape (n, 3)");
          c.rgb.assign(a.data(), a.data() + a.size());
        }
        if (!label.is_none()) {
          CArray<uint32_t> a = CArray<uint32_t>::ensure(label);
          if (!a || a.size() != xyz.shape(0)) throw py::value_error("label: expected shape (n,)");
          c.label.assign(a.data(), a.data() + a.size());
        }
        std::vector<uint32_t> labels;
        Frame f;
        {
          py::gil_scoped_release nogil;
          f = guard([&] { return organiseCloud(c, Intrinsics{fx, fy, cx, cy}, width, height, &labels); });
        }
        return py::make_tuple(image(f.rgb, height, width, 3), image(f.xyz, height, width, 3), image(labels, height, width));
      },
      py::arg("xyz"), py::arg("rgb"), py::arg("label"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
      py::arg("width"), py::arg("height"),
      "Projects an unorganised cloud onto a width x height image (nearest point per pixel): (rgb, xyz, labels).");

  m.def(
      "default_params",
      []() {
        TagParams p;
        ParamTable t = tagTable(p);
        py::dict d;
        for (const auto& kv : t.entries) d[py::str(kv.first)] = kv.second.second();
        return d;
      },
      "Every tagging parameter by name with its default.");

  m.def("colour_names", []() {
    std::vector<std::string> v(colourNames().begin(), colourNames().end());
    return v;
  });
  m.def("colour_name", [](int r, int g, int b) {
    if (r < 0 || r > 255 || g < 0 || g > 255 || b < 0 || b > 255) throw py::value_error("colour components are 0..255");
    return std::string(colourNames()[colourIndex(r, g, b)]);
  }, py::arg("r"), py::arg("g"), py::arg("b"), "The colour name (one of colour_names()) of an RGB colour.");

  py::class_<BackgroundModel>(m, "BackgroundModel")
      .def(py::init([](int width, int height, const py::dict& params) {
             return guard([&] { return std::make_unique<BackgroundModel>(width, height, backgroundParamsFrom(params)); });
           }),
           py::arg("width"), py::arg("height"), py::arg("params") = py::dict())
      .def(
          "add",
          [](BackgroundModel& b, const CArray<uint8_t>& rgb, const std::vector<double>& pose) {
            checkImage(rgb, 3, "rgb", b.height(), b.width());
            std::vector<uint8_t> v(rgb.data(), rgb.data() + rgb.size());
            const Pose2D p = poseFrom(pose);
            py::gil_scoped_release nogil;
            guard([&] { b.add(v, p); return 0; });
          },
          py::arg("rgb"), py::arg("odometry"))
      .def("status", [](const BackgroundModel& b) { return std::string(statusName(b.status())); })
      .def("explain", &BackgroundModel::explain)
      .def_property_readonly("frames", &BackgroundModel::frames)
      .def_property_readonly("unstable_fraction", &BackgroundModel::unstableFraction)
      .def_property_readonly("max_translation", &BackgroundModel::maxTranslation)
      .def_property_readonly("max_rotation", &BackgroundModel::maxRotation)
      .def_property_readonly("max_image_shift", &BackgroundModel::maxImageShift)
      .def("background_image",
           [](const BackgroundModel& b) {
             std::vector<uint8_t> img;
             {
               py::gil_scoped_release nogil;
               img = guard([&] { return b.backgroundImage(); });
             }
             return image(img, b.height(), b.width(), 3);
           })
      .def(
          "foreground",
          [](const BackgroundModel& b, const CArray<uint8_t>& rgb, bool with_reference) -> py::object {
            checkImage(rgb, 3, "rgb", b.height(), b.width());
            std::vector<uint8_t> v(rgb.data(), rgb.data() + rgb.size()), fg, ref;
            {
              py::gil_scoped_release nogil;
              fg = guard([&] { return b.foreground(v, with_reference ? &ref : nullptr); });
            }
            if (!with_reference) return image(fg, b.height(), b.width());
            return py::make_tuple(image(fg, b.height(), b.width()), image(ref, b.height(), b.width(), 3));
          },
          py::arg("rgb"), py::arg("with_reference") = false,
          "Foreground mask (h, w) uint8, 255 = foreground; with_reference: (mask, the nearest background colours).");

  m.def(
      "detect_dots",
      [](const CArray<uint8_t>& rgb, const CArray<float>& xyz, const py::object& foreground, const py::object& extrinsics,
         const py::dict& params, const py::object& background) {
        Frame f = frameFrom(rgb, xyz);
        std::vector<uint8_t> fg = maskFrom(foreground, f.height, f.width, "foreground");
        std::vector<uint8_t> bg = backgroundFrom(background, f.height, f.width);
        const Eigen::Isometry3d T = isometryFrom(extrinsics);
        const TagParams p = tagParamsFrom(params);
        DotResult r;
        {
          py::gil_scoped_release nogil;
          r = guard([&] { return detectDots(f, fg, T, p.dot, bg); });
        }
        return dotsDict(r);
      },
      py::arg("rgb"), py::arg("xyz"), py::arg("foreground") = py::none(), py::arg("extrinsics") = py::none(),
      py::arg("params") = py::dict(), py::arg("background") = py::none(), "Laser-dot detection: dict(outcome, candidates (best first), rejected).");

  m.def(
      "segment",
      [](const CArray<uint8_t>& rgb, const CArray<float>& xyz, double row, double col, const py::dict& params) {
        Frame f = frameFrom(rgb, xyz);
        const TagParams p = tagParamsFrom(params);
        SegmentResult r;
        {
          py::gil_scoped_release nogil;
          r = guard([&] { return segmentSeeded(f, row, col, p.segment); });
        }
        return segmentDict(r, f.height, f.width);
      },
      py::arg("rgb"), py::arg("xyz"), py::arg("row"), py::arg("col"), py::arg("params") = py::dict(),
      "Seeded segmentation at the dot (row, col): dict(outcome, message, mask, points, seed, planes, ...).");

  m.def(
      "extract_planes",
      [](const CArray<float>& xyz, const py::dict& params) {
        checkImage(xyz, 3, "xyz");
        Frame f;
        f.height = static_cast<int>(xyz.shape(0));
        f.width = static_cast<int>(xyz.shape(1));
        f.xyz.assign(xyz.data(), xyz.data() + xyz.size());
        f.rgb.assign(size_t(3) * f.size(), 0);
        const TagParams p = tagParamsFrom(params);
        PlaneSet ps;
        {
          py::gil_scoped_release nogil;
          ps = guard([&] { return extractPlanes(f, p.segment.planes); });
        }
        return py::make_tuple(planesList(ps, {}), image(ps.pixel_plane, f.height, f.width));
      },
      py::arg("xyz"), py::arg("params") = py::dict(),
      "The dominant planes (RANSAC), largest first, and per pixel the index of its plane (-1 none).");

  m.def(
      "pixel_normals",
      [](const CArray<float>& xyz, int step) {
        checkImage(xyz, 3, "xyz");
        Frame f;
        f.height = static_cast<int>(xyz.shape(0));
        f.width = static_cast<int>(xyz.shape(1));
        f.xyz.assign(xyz.data(), xyz.data() + xyz.size());
        f.rgb.assign(size_t(3) * f.size(), 0);
        std::vector<float> n;
        {
          py::gil_scoped_release nogil;
          n = guard([&] { return pixelNormals(f, step); });
        }
        return image(n, f.height, f.width, 3);
      },
      py::arg("xyz"), py::arg("step") = 3, "Per-pixel normals (h, w, 3) towards the sensor, NaN where undefined.");

  m.def(
      "tag",
      [](const CArray<uint8_t>& rgb, const CArray<float>& xyz, const py::object& dot, const py::object& foreground,
         const std::vector<double>& robot, const py::object& extrinsics, const py::dict& params,
         const py::object& background) {
        Frame f = frameFrom(rgb, xyz);
        std::vector<double> d;
        if (!dot.is_none()) d = dot.cast<std::vector<double>>();
        std::vector<uint8_t> fg = maskFrom(foreground, f.height, f.width, "foreground");
        std::vector<uint8_t> bg = backgroundFrom(background, f.height, f.width);
        const Eigen::Isometry3d T = isometryFrom(extrinsics);
        const Pose2D pose = poseFrom(robot);
        const TagParams p = tagParamsFrom(params);
        TagResult r;
        {
          py::gil_scoped_release nogil;
          r = guard([&] { return Tagger(p).tag(f, d, fg, pose, T, bg); });
        }
        py::dict out;
        out["outcome"] = outcomeName(r.outcome);
        out["message"] = r.message;
        out["detected"] = r.detected;
        out["dots"] = r.detected ? py::object(dotsDict(r.dots)) : py::object(py::none());
        out["dot"] = r.dot_row >= 0 ? py::cast(std::vector<double>{r.dot_row, r.dot_col}) : py::none();
        const bool segmented = !r.segment.mask.empty();
        out["segment"] = segmented ? py::object(segmentDict(r.segment, f.height, f.width)) : py::object(py::none());
        const bool tagged = r.outcome == TagOutcome::Tagged;
        out["measures"] = tagged ? py::object(measuresDict(r.measures)) : py::object(py::none());
        out["pose"] = tagged ? py::cast(std::vector<double>{r.x, r.y, r.theta}) : py::none();
        out["view"] = tagged ? py::object(viewDict(r.view)) : py::object(py::none());
        return out;
      },
      py::arg("rgb"), py::arg("xyz"), py::arg("dot") = py::none(), py::arg("foreground") = py::none(),
      py::arg("robot") = std::vector<double>{0, 0, 0}, py::arg("extrinsics") = py::none(), py::arg("params") = py::dict(),
      py::arg("background") = py::none(),
      "The whole tagging pipeline on one frame; dot (row, col) or None to detect it.");

  py::class_<Recogniser>(m, "Recogniser")
      .def(py::init([](int features, double ratio, int min_inliers) {
             RecognitionParams p;
             p.features = features;
             p.ratio = ratio;
             p.min_inliers = min_inliers;
             return guard([&] { return std::make_unique<Recogniser>(p); });
           }),
           py::arg("features") = 500, py::arg("ratio") = 0.8, py::arg("min_inliers") = 8)
      .def(
          "add",
          [](Recogniser& r, const std::string& label, const std::string& concept, const CArray<uint8_t>& rgb,
             const py::object& mask, double resolution) {
            NormalisedView v = viewFrom(rgb, mask, resolution);
            py::gil_scoped_release nogil;
            return guard([&] { return r.add(label, concept, v); });
          },
          py::arg("label"), py::arg("concept"), py::arg("rgb"), py::arg("mask") = py::none(), py::arg("resolution") = 0.003)
      .def(
          "match",
          [](const Recogniser& r, const CArray<uint8_t>& rgb, const py::object& mask, double resolution) {
            NormalisedView v = viewFrom(rgb, mask, resolution);
            std::vector<RecognitionMatch> ms;
            {
              py::gil_scoped_release nogil;
              ms = guard([&] { return r.match(v); });
            }
            py::list l;
            for (const auto& x : ms) {
              py::dict d;
              d["index"] = x.index;
              d["label"] = x.label;
              d["concept"] = x.concept;
              d["keypoints"] = x.keypoints;
              d["matches"] = x.matches;
              d["inliers"] = x.inliers;
              d["score"] = x.score;
              l.append(d);
            }
            return l;
          },
          py::arg("rgb"), py::arg("mask") = py::none(), py::arg("resolution") = 0.003)
      .def(
          "keypoints",
          [](const Recogniser& r, const CArray<uint8_t>& rgb, const py::object& mask) {
            NormalisedView v = viewFrom(rgb, mask, 0.003);
            py::gil_scoped_release nogil;
            return guard([&] { return r.keypoints(v); });
          },
          py::arg("rgb"), py::arg("mask") = py::none())
      .def("__len__", &Recogniser::size);
}

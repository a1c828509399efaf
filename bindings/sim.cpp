// Bindings of cpp/sim: the simulated RGB-D camera. Objects and settings as dicts, images as numpy.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "sim/camera.hpp"

namespace py = pybind11;
using namespace knowbot::sim;
using knowbot::perception::PerceptionError;

namespace {

template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

template <typename T>
T get(const py::dict& d, const char* key, T dflt) {
  return d.contains(key) ? d[key].cast<T>() : dflt;
}

std::array<uint8_t, 3> colourFrom(const py::handle& h, const std::string& field) {
  std::vector<int> v = h.cast<std::vector<int>>();
  if (v.size() != 3) throw PerceptionError("a colour is [r, g, b] with 0..255 components", "", field);
  std::array<uint8_t, 3> c{};
  for (int q = 0; q < 3; ++q) {
    if (v[q] < 0 || v[q] > 255) throw PerceptionError("a colour is [r, g, b] with 0..255 components", "", field);
    c[q] = static_cast<uint8_t>(v[q]);
  }
  return c;
}

SimScene sceneFrom(const py::list& objects, const py::dict& scene) {
  SimScene sc;
  int k = 0;
  for (const auto& h : objects) {
    const py::dict d = h.cast<py::dict>();
    const std::string field = "objects[" + std::to_string(k++) + "]";
    SimObject o;
    o.label = get<std::string>(d, "label", "");
    const std::string shape = get<std::string>(d, "shape", "box");
    if (shape == "box") o.shape = Shape::Box;
    else if (shape == "cylinder") o.shape = Shape::Cylinder;
    else throw PerceptionError("shape must be box or cylinder, not '" + shape + "'", "", field + ".shape");
    o.x = get<double>(d, "x", 0);
    o.y = get<double>(d, "y", 0);
    o.z = get<double>(d, "z", 0);
    o.theta = get<double>(d, "theta", 0);
    o.width = get<double>(d, "width", 0.5);
    o.depth = get<double>(d, "depth", o.width);
    o.height = get<double>(d, "height", 0.5);
    if (d.contains("colour")) o.colour = colourFrom(d["colour"], field + ".colour");
    if (d.contains("texture") && !d["texture"].is_none()) {
      CArray<uint8_t> t = CArray<uint8_t>::ensure(d["texture"]);
      if (!t || t.ndim() != 3 || t.shape(2) != 3) throw py::value_error(field + ".texture: expected shape (h, w, 3) uint8");
      o.texture_height = static_cast<int>(t.shape(0));
      o.texture_width = static_cast<int>(t.shape(1));
      o.texture.assign(t.data(), t.data() + t.size());
    }
    sc.objects.push_back(std::move(o));
  }
  sc.floor = get<bool>(scene, "floor", true);
  if (scene.contains("floor_colour")) sc.floor_colour = colourFrom(scene["floor_colour"], "floor_colour");
  sc.ambient = get<double>(scene, "ambient", sc.ambient);
  if (scene.contains("light")) {
    std::vector<double> l = scene["light"].cast<std::vector<double>>();
    if (l.size() != 3) throw PerceptionError("light is [x, y, z]", "", "light");
    sc.light = Eigen::Vector3d(l[0], l[1], l[2]).normalized();
  }
  return sc;
}

CameraModel cameraFrom(const py::dict& d) {
  CameraModel c;
  c.width = get<int>(d, "width", c.width);
  c.height = get<int>(d, "height", c.height);
  c.K.fx = get<double>(d, "fx", c.K.fx);
  c.K.fy = get<double>(d, "fy", c.K.fy);
  c.K.cx = get<double>(d, "cx", c.K.cx);
  c.K.cy = get<double>(d, "cy", c.K.cy);
  c.min_range = get<double>(d, "min_range", c.min_range);
  c.max_range = get<double>(d, "max_range", c.max_range);
  if (d.contains("extrinsics") && !d["extrinsics"].is_none()) {
    CArray<double> a = CArray<double>::ensure(d["extrinsics"]);
    if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) throw py::value_error("extrinsics: expected a 4 x 4 matrix");
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int q = 0; q < 4; ++q) M(r, q) = a.at(r, q);
    c.sensor_to_robot.matrix() = M;
  }
  return c;
}

LaserDotStyle styleFrom(const py::dict& d) {
  LaserDotStyle s;
  s.colour = get<std::string>(d, "colour", s.colour);
  s.radius = get<double>(d, "radius", s.radius);
  s.brightness = get<double>(d, "brightness", s.brightness);
  return s;
}

NoiseModel noiseFrom(const py::object& o) {
  NoiseModel n;
  if (o.is_none()) {
    n.enabled = false;
    return n;
  }
  const py::dict d = o.cast<py::dict>();
  static const char* known[] = {"sigma0", "sigma2", "edge_missing", "edge_band", "edge_jump", "grazing_deg",
                                "dropout", "rgb_sigma", "seed", "enabled"};
  for (auto item : d) {
    const std::string k = item.first.cast<std::string>();
    bool ok = false;
    for (const char* q : known) ok = ok || k == q;
    if (!ok) throw PerceptionError("unknown noise parameter '" + k + "'", "", "noise");
  }
  n.enabled = get<bool>(d, "enabled", true);
  n.sigma0 = get<double>(d, "sigma0", n.sigma0);
  n.sigma2 = get<double>(d, "sigma2", n.sigma2);
  n.edge_missing = get<double>(d, "edge_missing", n.edge_missing);
  n.edge_band = get<int>(d, "edge_band", n.edge_band);
  n.edge_jump = get<double>(d, "edge_jump", n.edge_jump);
  n.grazing_deg = get<double>(d, "grazing_deg", n.grazing_deg);
  n.dropout = get<double>(d, "dropout", n.dropout);
  n.rgb_sigma = get<double>(d, "rgb_sigma", n.rgb_sigma);
  n.seed = get<unsigned>(d, "seed", n.seed);
  return n;
}

template <typename T>
py::array_t<T> image(const std::vector<T>& v, int h, int w, int ch = 1) {
  std::vector<py::ssize_t> shape = {h, w};
  if (ch > 1) shape.push_back(ch);
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

Eigen::Vector3d vec3(const std::vector<double>& v, const char* name) {
  if (v.size() != 3) throw PerceptionError(std::string(name) + " is [x, y, z]", "", name);
  return {v[0], v[1], v[2]};
}

}  // namespace

void bind_sim(py::module_& m) {
  m.def(
      "render",
      [](const py::list& objects, const py::dict& camera, const std::vector<double>& robot, const py::object& laser,
         const py::object& noise, const py::dict& scene) {
        SimScene sc = sceneFrom(objects, scene);
        CameraModel cam = cameraFrom(camera);
        if (robot.size() != 3) throw py::value_error("robot: expected (x, y, theta)");
        const knowbot::perception::Pose2D pose{robot[0], robot[1], robot[2]};
        LaserPointer lp;
        if (!laser.is_none()) {
          const py::dict d = laser.cast<py::dict>();
          lp.on = true;
          lp.origin = vec3(d["origin"].cast<std::vector<double>>(), "laser.origin");
          lp.target = vec3(d["target"].cast<std::vector<double>>(), "laser.target");
          lp.style = styleFrom(d);
        }
        const NoiseModel nz = noiseFrom(noise);
        SimFrame f;
        {
          py::gil_scoped_release nogil;
          f = render(sc, cam, pose, lp, nz);
        }
        py::dict out;
        out["rgb"] = image(f.rgb, f.height, f.width, 3);
        out["depth"] = image(f.depth, f.height, f.width);
        out["labels"] = image(f.labels, f.height, f.width);
        out["dot_visible"] = f.dot_visible;
        out["dot"] = f.dot_visible ? py::cast(std::vector<double>{f.dot_row, f.dot_col}) : py::none();
        out["dot_point"] = lp.on && f.dot_object != -1
                               ? py::cast(std::vector<double>{f.dot_point.x(), f.dot_point.y(), f.dot_point.z()})
                               : py::none();
        out["dot_object"] = f.dot_object;
        return out;
      },
      py::arg("objects"), py::arg("camera") = py::dict(), py::arg("robot") = std::vector<double>{0, 0, 0},
      py::arg("laser") = py::none(), py::arg("noise") = py::none(), py::arg("scene") = py::dict(),
      "Renders boxes and cylinders over a floor: dict(rgb, depth (NaN = missing), labels (object index, -2 floor,\n"
      "-1 nothing), dot_visible, dot (row, col), dot_point, dot_object). noise None = a perfect sensor.");

  m.def(
      "draw_laser_dot",
      [](const CArray<uint8_t>& rgb, double row, double col, const std::string& colour, double radius, double brightness) {
        if (rgb.ndim() != 3 || rgb.shape(2) != 3) throw py::value_error("rgb: expected shape (height, width, 3)");
        const int h = static_cast<int>(rgb.shape(0)), w = static_cast<int>(rgb.shape(1));
        std::vector<uint8_t> v(rgb.data(), rgb.data() + rgb.size());
        LaserDotStyle s;
        s.colour = colour;
        s.radius = radius;
        s.brightness = brightness;
        drawLaserDot(v, w, h, row, col, s);
        return image(v, h, w, 3);
      },
      py::arg("rgb"), py::arg("row"), py::arg("col"), py::arg("colour") = "red", py::arg("radius") = 2.0,
      py::arg("brightness") = 2.0, "A copy of the image with a laser dot centred at the sub-pixel (row, col).");

  m.def(
      "cast_ray",
      [](const py::list& objects, const std::vector<double>& origin, const std::vector<double>& direction,
         const py::dict& scene) -> py::object {
        SimScene sc = sceneFrom(objects, scene);
        double t = 0;
        int obj = -1;
        Eigen::Vector3d n;
        const Eigen::Vector3d o = vec3(origin, "origin"), d = vec3(direction, "direction");
        if (!castRay(sc, o, d, t, obj, n)) return py::none();
        const Eigen::Vector3d p = o + t * d;
        return py::make_tuple(std::vector<double>{p.x(), p.y(), p.z()}, obj, std::vector<double>{n.x(), n.y(), n.z()});
      },
      py::arg("objects"), py::arg("origin"), py::arg("direction"), py::arg("scene") = py::dict(),
      "The first surface along a ray: (point, object index (-2 floor), normal) or None.");

  m.def(
      "optical_to_robot",
      [](double height, double tilt, double forward) {
        const Eigen::Matrix4d M = knowbot::perception::opticalToRobot(height, tilt, forward).matrix();
        py::array_t<double> a({4, 4});
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = M(r, c);
        return a;
      },
      py::arg("height") = 1.0, py::arg("tilt") = 0.0, py::arg("forward") = 0.0,
      "Extrinsics (sensor optical frame -> robot) of a camera at a height, pitched down by tilt radians.");
}

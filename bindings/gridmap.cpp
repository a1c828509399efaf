// Bindings of cpp/gridmap: numpy in and out, parameters by name, GIL released during the build.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <map>
#include <string>

#include "gridmap/builder.hpp"

namespace py = pybind11;
using namespace knowbot::gridmap;

namespace {

template <typename T>
using CArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

template <typename T>
py::array_t<T> toArray(const std::vector<T>& v, int h, int w) {
  py::array_t<T> a({h, w});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

GrayImage imageFrom(const CArray<uint8_t>& img) {
  if (img.ndim() != 2) throw py::value_error("image: expected a 2-D uint8 array (height, width), got " + std::to_string(img.ndim()) + " dimensions");
  GrayImage g;
  g.height = static_cast<int>(img.shape(0));
  g.width = static_cast<int>(img.shape(1));
  if (g.width == 0 || g.height == 0) throw py::value_error("image: empty array");
  g.pixels.assign(img.data(), img.data() + img.size());
  return g;
}

CArray<double> rows(const py::object& o, int cols, const char* name) {
  CArray<double> a = o.is_none() ? CArray<double>(std::vector<py::ssize_t>{0, cols}) : CArray<double>::ensure(o);
  if (!a) throw py::value_error(std::string(name) + ": expected a numeric array");
  if (a.size() == 0) return CArray<double>(std::vector<py::ssize_t>{0, cols});
  if (a.ndim() != 2 || a.shape(1) != cols)
    throw py::value_error(std::string(name) + ": expected shape (n, " + std::to_string(cols) + ")");
  return a;
}

/** Sets the parameters named in a {stage: {name: value}} dict; unknown names are a ValueError. */
void applyParams(BuildParams& p, const py::dict& d) {
  std::map<std::string, std::function<void(const py::handle&)>> set = {
      {"classify.mode", [&](const py::handle& v) { p.classify.mode = v.cast<std::string>(); }},
      {"classify.negate", [&](const py::handle& v) { p.classify.negate = v.cast<bool>(); }},
      {"classify.occupied_thresh", [&](const py::handle& v) { p.classify.occupied_thresh = v.cast<double>(); }},
      {"classify.free_thresh", [&](const py::handle& v) { p.classify.free_thresh = v.cast<double>(); }},
      {"classify.unknown_tolerance", [&](const py::handle& v) { p.classify.unknown_tolerance = v.cast<int>(); }},
      {"classify.peak_min_fraction", [&](const py::handle& v) { p.classify.peak_min_fraction = v.cast<double>(); }},
      {"walls.scales", [&](const py::handle& v) { p.walls.scales = v.cast<std::vector<int>>(); }},
      {"walls.theta_step_deg", [&](const py::handle& v) { p.walls.theta_step_deg = v.cast<double>(); }},
      {"walls.min_wall_length", [&](const py::handle& v) { p.walls.min_wall_length = v.cast<double>(); }},
      {"walls.direction_tolerance_deg", [&](const py::handle& v) { p.walls.direction_tolerance_deg = v.cast<double>(); }},
      {"walls.min_line_spacing", [&](const py::handle& v) { p.walls.min_line_spacing = v.cast<double>(); }},
      {"walls.secondary_fraction", [&](const py::handle& v) { p.walls.secondary_fraction = v.cast<double>(); }},
      {"walls.max_lines_per_scale", [&](const py::handle& v) { p.walls.max_lines_per_scale = v.cast<int>(); }},
      {"cells.min_connect_pixels", [&](const py::handle& v) { p.cells.min_connect_pixels = v.cast<int>(); }},
      {"objects.min_overlap_fraction", [&](const py::handle& v) { p.objects.min_overlap_fraction = v.cast<double>(); }},
      {"areas.door_ratio", [&](const py::handle& v) { p.areas.door_ratio = v.cast<double>(); }},
      {"areas.min_persistence", [&](const py::handle& v) { p.areas.min_persistence = v.cast<double>(); }},
      {"areas.min_area", [&](const py::handle& v) { p.areas.min_area = v.cast<double>(); }},
      {"areas.min_width", [&](const py::handle& v) { p.areas.min_width = v.cast<double>(); }},
      {"areas.speck_area", [&](const py::handle& v) { p.areas.speck_area = v.cast<double>(); }},
      {"areas.furniture_size", [&](const py::handle& v) { p.areas.furniture_size = v.cast<double>(); }},
      {"areas.door_thickness", [&](const py::handle& v) { p.areas.door_thickness = v.cast<double>(); }},
      {"areas.door_extension", [&](const py::handle& v) { p.areas.door_extension = v.cast<double>(); }},
      {"areas.max_opening", [&](const py::handle& v) { p.areas.max_opening = v.cast<double>(); }},
      {"areas.opening_band", [&](const py::handle& v) { p.areas.opening_band = v.cast<double>(); }},
      {"areas.min_wall_piece", [&](const py::handle& v) { p.areas.min_wall_piece = v.cast<double>(); }},
      {"areas.passage_side_weight", [&](const py::handle& v) { p.areas.passage_side_weight = v.cast<double>(); }},
      {"graph.entrance_offset", [&](const py::handle& v) { p.graph.entrance_offset = v.cast<double>(); }},
      {"graph.door_search", [&](const py::handle& v) { p.graph.door_search = v.cast<double>(); }},
      {"graph.min_passage_pixels", [&](const py::handle& v) { p.graph.min_passage_pixels = v.cast<int>(); }},
  };
  for (auto item : d) {
    const std::string key = item.first.cast<std::string>();
    auto it = set.find(key);
    if (it == set.end()) {
      std::string names;
      for (const auto& kv : set) names += (names.empty() ? "" : ", ") + kv.first;
      throw py::value_error("unknown parameter '" + key + "'; known: " + names);
    }
    try {
      it->second(item.second);
    } catch (const py::cast_error&) {
      throw py::value_error("parameter '" + key + "' has the wrong type");
    }
  }
}

py::dict reportDict(const ClassifyReport& r) {
  py::dict d;
  d["mode"] = r.mode;
  d["free_value"] = r.free_value;
  d["unknown_value"] = r.unknown_value;
  d["free_cut"] = r.free_cut;
  d["occupied_cut"] = r.occupied_cut;
  d["free"] = r.free;
  d["occupied"] = r.occupied;
  d["unknown"] = r.unknown;
  return d;
}

MapFrame frameFrom(const py::dict& f, int w, int h) {
  MapFrame m;
  m.width = w;
  m.height = h;
  m.resolution = f.contains("resolution") ? f["resolution"].cast<double>() : 0.05;
  m.origin_x = f.contains("origin_x") ? f["origin_x"].cast<double>() : 0.0;
  m.origin_y = f.contains("origin_y") ? f["origin_y"].cast<double>() : 0.0;
  m.origin_theta = f.contains("origin_theta") ? f["origin_theta"].cast<double>() : 0.0;
  return m;
}

py::dict resultDict(const SemanticMapResult& r) {
  const int W = r.grid.frame.width, H = r.grid.frame.height;
  py::dict out;
  out["classification"] = reportDict(r.classification);
  out["state"] = toArray(r.grid.data, H, W);

  py::dict walls;
  walls["theta"] = r.walls.theta;
  walls["directions"] = r.walls.directions;
  walls["direction_weights"] = r.walls.direction_weights;
  py::array_t<double> lines({static_cast<py::ssize_t>(r.walls.lines.size()), static_cast<py::ssize_t>(4)});
  auto L = lines.mutable_unchecked<2>();
  for (size_t k = 0; k < r.walls.lines.size(); ++k) {
    L(k, 0) = r.walls.lines[k].axis;
    L(k, 1) = r.walls.lines[k].offset;
    L(k, 2) = r.walls.lines[k].votes;
    L(k, 3) = r.walls.lines[k].scale;
  }
  walls["lines"] = lines;
  walls["extent"] = std::vector<double>{r.walls.u_min, r.walls.u_max, r.walls.v_min, r.walls.v_max};
  out["walls"] = walls;

  py::dict cells;
  cells["theta"] = r.cells.theta;
  cells["us"] = r.cells.us;
  cells["vs"] = r.cells.vs;
  cells["x_min"] = r.cells.x_min;
  cells["y_min"] = r.cells.y_min;
  py::array_t<double> ca({static_cast<py::ssize_t>(r.cells.cells.size()), static_cast<py::ssize_t>(11)});
  auto C = ca.mutable_unchecked<2>();
  for (size_t k = 0; k < r.cells.cells.size(); ++k) {
    const Cell& c = r.cells.cells[k];
    const double v[11] = {double(c.id), double(c.i), double(c.j), c.u0, c.u1, c.v0, c.v1,
                          double(c.pixels), double(c.free), double(c.occupied), double(c.unknown)};
    for (int q = 0; q < 11; ++q) C(k, q) = v[q];
  }
  cells["cells"] = ca;
  py::array_t<int> con({static_cast<py::ssize_t>(r.cells.connect.size()), static_cast<py::ssize_t>(3)});
  auto K = con.mutable_unchecked<2>();
  for (size_t k = 0; k < r.cells.connect.size(); ++k) {
    K(k, 0) = r.cells.connect[k].first;
    K(k, 1) = r.cells.connect[k].second;
    K(k, 2) = r.cells.connect_width[k];
  }
  cells["connect"] = con;
  cells["pixel_cell"] = toArray(r.cells.pixel_cell, H, W);
  cells["cell_area"] = r.cell_area;
  out["cells"] = cells;

  py::list objs;
  for (const auto& o : r.objects) {
    py::dict d;
    d["cells"] = o.cells;
    d["overlap"] = o.overlap;
    d["centre_cell"] = o.centre_cell;
    d["width_sgm"] = o.width_sgm;
    d["depth_sgm"] = o.depth_sgm;
    d["area_sgm"] = o.area_sgm;
    objs.append(d);
  }
  out["objects"] = objs;

  py::dict areas;
  areas["labels"] = toArray(r.areas.labels, H, W);
  areas["distance"] = toArray(r.areas.distance, H, W);
  areas["barrier"] = toArray(r.areas.barrier, H, W);
  if (!r.areas.opening.empty()) areas["opening"] = toArray(r.areas.opening, H, W);
  areas["unassigned_free"] = r.areas.unassigned_free;
  py::list al;
  for (const auto& a : r.areas.areas) {
    py::dict d;
    d["id"] = a.id;
    d["tag"] = a.tag;
    d["pixels"] = a.pixels;
    d["peak"] = std::vector<double>{a.peak_col, a.peak_row};
    d["peak_distance"] = a.peak_distance;
    al.append(d);
  }
  areas["areas"] = al;
  out["areas"] = areas;

  py::dict graph;
  py::list nodes, edges;
  for (const auto& n : r.graph.nodes) {
    py::dict d;
    d["id"] = n.id;
    d["kind"] = n.kind;
    d["area"] = n.area;
    d["area_b"] = n.area_b;
    d["door"] = n.door;
    d["pixel"] = std::vector<double>{n.col, n.row};
    d["cell"] = n.cell;
    nodes.append(d);
  }
  for (const auto& e : r.graph.edges) {
    py::dict d;
    d["a"] = e.a;
    d["b"] = e.b;
    d["behaviour"] = e.behaviour;
    d["length"] = e.length;
    edges.append(d);
  }
  graph["nodes"] = nodes;
  graph["edges"] = edges;
  out["graph"] = graph;
  out["seconds"] = r.seconds;
  return out;
}

}  // namespace

void bind_gridmap(py::module_& m) {
  m.def(
      "read_gray_image",
      [](const std::string& path) {
        GrayImage g;
        {
          py::gil_scoped_release nogil;
          g = readGrayImage(path);
        }
        py::dict info;
        info["channels"] = g.source_channels;
        info["depth"] = g.source_depth;
        return py::make_tuple(toArray(g.pixels, g.height, g.width), info);
      },
      py::arg("path"), "Reads an image file as an 8-bit grey (H, W) array; returns (array, info).");

  m.def(
      "write_png16",
      [](const std::string& path, const CArray<uint16_t>& a) {
        if (a.ndim() != 2) throw py::value_error("write_png16: expected a 2-D uint16 array");
        std::vector<uint16_t> px(a.data(), a.data() + a.size());
        writePng16(path, static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)), px);
      },
      py::arg("path"), py::arg("labels"), "Writes a 16-bit single-channel PNG.");

  m.def(
      "read_png16",
      [](const std::string& path) {
        int w = 0, h = 0;
        std::vector<uint16_t> px = readPng16(path, w, h);
        return toArray(px, h, w);
      },
      py::arg("path"), "Reads a 16-bit single-channel PNG as a uint16 (H, W) array.");

  m.def(
      "classify",
      [](const CArray<uint8_t>& image, const py::dict& params) {
        GrayImage g = imageFrom(image);
        BuildParams p;
        applyParams(p, params);
        MapFrame f;
        f.width = g.width;
        f.height = g.height;
        ClassifyReport rep;
        OccupancyGrid grid;
        {
          py::gil_scoped_release nogil;
          grid = classify(g, f, p.classify, &rep);
        }
        return py::make_tuple(toArray(grid.data, g.height, g.width), reportDict(rep));
      },
      py::arg("image"), py::arg("params") = py::dict(),
      "Classifies a grey map image: returns (states (H, W) uint8 with 0 free, 1 occupied, 2 unknown, report).");

  m.def(
      "build",
      [](const CArray<uint8_t>& image, const py::dict& frame, const py::object& tags, const py::object& doors,
         const py::object& objects, bool automatic, const py::dict& params, const py::object& progress) {
        BuildInput in;
        in.image = imageFrom(image);
        in.frame = frameFrom(frame, in.image.width, in.image.height);
        auto t = rows(tags, 2, "tags").unchecked<2>();
        for (py::ssize_t k = 0; k < t.shape(0); ++k) in.tags.push_back({t(k, 0), t(k, 1)});
        auto d = rows(doors, 4, "doors").unchecked<2>();
        for (py::ssize_t k = 0; k < d.shape(0); ++k) in.doors.push_back({d(k, 0), d(k, 1), d(k, 2), d(k, 3)});
        auto o = rows(objects, 5, "objects").unchecked<2>();
        for (py::ssize_t k = 0; k < o.shape(0); ++k) in.objects.push_back({o(k, 0), o(k, 1), o(k, 2), o(k, 3), o(k, 4)});
        in.automatic = automatic;
        BuildParams p;
        applyParams(p, params);
        std::function<void(const std::string&)> cb;
        if (!progress.is_none()) {
          cb = [&progress](const std::string& stage) {
            py::gil_scoped_acquire gil;
            progress(stage);
          };
        }
        SemanticMapResult r;
        {
          py::gil_scoped_release nogil;
          r = GridMapBuilder(p).build(in, cb);
        }
        return resultDict(r);
      },
      py::arg("image"), py::arg("frame"), py::arg("tags") = py::none(), py::arg("doors") = py::none(),
      py::arg("objects") = py::none(), py::arg("automatic") = false, py::arg("params") = py::dict(),
      py::arg("progress") = py::none(),
      "Runs the whole pipeline. tags (n, 2) [col, row]; doors (n, 4) [col, row, theta, width]; objects (n, 5)\n"
      "[col, row, theta, width, depth], pixels and map-frame radians. Returns a dict of numpy arrays and lists.");

  m.def(
      "shortest_path",
      [](int n_nodes, const CArray<double>& edges, int from, int to) {
        if (edges.size() && (edges.ndim() != 2 || edges.shape(1) != 3)) throw py::value_error("edges: expected shape (m, 3) [a, b, length]");
        TopoGraph g;
        g.nodes.resize(n_nodes);
        for (py::ssize_t k = 0; edges.size() && k < edges.shape(0); ++k) {
          const int a = static_cast<int>(edges.at(k, 0)), b = static_cast<int>(edges.at(k, 1));
          if (a < 0 || b < 0 || a >= n_nodes || b >= n_nodes) throw py::value_error("edges: node id out of range");
          g.edges.push_back({a, b, "", edges.at(k, 2)});
        }
        double len = 0;
        std::vector<int> path = g.shortestPath(from, to, &len);
        return py::make_tuple(path, len);
      },
      py::arg("n_nodes"), py::arg("edges"), py::arg("source"), py::arg("target"),
      "Dijkstra over an undirected graph: returns (node path, length); an empty path when unreachable.");
}

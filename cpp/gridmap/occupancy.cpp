#include "gridmap/occupancy.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace knowbot {
namespace gridmap {

std::array<double, 2> MapFrame::toWorld(double col, double row) const {
  const double lx = col * resolution, ly = (height - row) * resolution;
  const double c = std::cos(origin_theta), s = std::sin(origin_theta);
  return {origin_x + c * lx - s * ly, origin_y + s * lx + c * ly};
}

std::array<double, 2> MapFrame::toPixel(double x, double y) const {
  const double dx = x - origin_x, dy = y - origin_y;
  const double c = std::cos(origin_theta), s = std::sin(origin_theta);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return {lx / resolution, height - ly / resolution};
}

OccupancyGrid classify(const GrayImage& image, const MapFrame& frame, const ClassifyParams& p, ClassifyReport* report) {
  if (image.width != frame.width || image.height != frame.height)
    throw GridMapError("classify: the image size does not match the map frame");
  if (p.unknown_tolerance < 0 || p.unknown_tolerance > 20) throw GridMapError("unknown_tolerance must be in [0, 20]");
  if (!(p.peak_min_fraction > 0 && p.peak_min_fraction < 0.5)) throw GridMapError("peak_min_fraction must be in (0, 0.5)");
  if (!(p.free_thresh >= 0 && p.free_thresh <= p.occupied_thresh && p.occupied_thresh <= 1))
    throw GridMapError("need 0 <= free_thresh <= occupied_thresh <= 1");

  OccupancyGrid grid;
  grid.frame = frame;
  grid.data.resize(image.pixels.size());
  ClassifyReport rep;
  rep.mode = p.mode;

  std::array<uint8_t, 256> lut{};
  if (p.mode == "auto") {
    std::array<long long, 256> hist{};
    for (uint8_t v : image.pixels) ++hist[p.negate ? 255 - v : v];
    const long long n = static_cast<long long>(image.pixels.size());
    const long long min_count = std::max<long long>(1, static_cast<long long>(p.peak_min_fraction * n));
    // Free: the brightest significant peak among the greys that are free by free_thresh, so that a map
    // of nothing but one mid grey (all unknown) has no free space.
    const int free_floor = static_cast<int>(std::floor(255.0 * (1.0 - p.free_thresh))) + 1;
    int free_value = -1;
    for (int v = 255; v >= free_floor && free_value < 0; --v)
      if (hist[v] >= min_count) free_value = v;
    if (free_value < 0)  // no significant free peak: the brightest free grey present, if any
      for (int v = 255; v >= free_floor && free_value < 0; --v)
        if (hist[v] > 0) free_value = v;
    if (free_value < 0) free_value = 255;  // nothing is free; the cuts below then classify no pixel free
    // Unknown: the most frequent significant mid grey, clearly darker than free.
    int unknown_value = -1;
    long long best = 0;
    for (int v = 40; v <= free_value - 2 * p.unknown_tolerance - 2; ++v)
      if (hist[v] >= min_count && hist[v] > best) { best = hist[v]; unknown_value = v; }
    int free_cut, occ_cut;
    if (unknown_value >= 0) {
      free_cut = (unknown_value + free_value + 1) / 2;
      occ_cut = unknown_value - p.unknown_tolerance;
    } else {
      free_cut = (free_value + 1) / 2;
      occ_cut = free_cut;
    }
    for (int v = 0; v < 256; ++v) {
      CellState s;
      if (v >= free_cut) s = CellState::Free;
      else if (v < occ_cut) s = CellState::Occupied;
      else s = CellState::Unknown;
      lut[v] = static_cast<uint8_t>(s);
    }
    rep.free_value = free_value;
    rep.unknown_value = unknown_value;
    rep.free_cut = free_cut;
    rep.occupied_cut = occ_cut;
    if (p.negate) {  // the LUT is indexed by raw grey
      std::array<uint8_t, 256> raw{};
      for (int v = 0; v < 256; ++v) raw[v] = lut[255 - v];
      lut = raw;
    }
  } else if (p.mode == "trinary" || p.mode == "scale") {
    for (int v = 0; v < 256; ++v) {
      const double occ = p.negate ? v / 255.0 : (255 - v) / 255.0;
      CellState s = occ > p.occupied_thresh ? CellState::Occupied : (occ < p.free_thresh ? CellState::Free : CellState::Unknown);
      lut[v] = static_cast<uint8_t>(s);
    }
  } else if (p.mode == "raw") {
    for (int v = 0; v < 256; ++v) {
      CellState s = CellState::Unknown;
      if (v <= 100) {
        const double occ = v / 100.0;
        s = occ > p.occupied_thresh ? CellState::Occupied : (occ < p.free_thresh ? CellState::Free : CellState::Unknown);
      }
      lut[v] = static_cast<uint8_t>(s);
    }
  } else {
    throw GridMapError("mode must be one of auto, trinary, scale, raw (got '" + p.mode + "')");
  }
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    const uint8_t s = lut[image.pixels[i]];
    grid.data[i] = s;
    if (s == static_cast<uint8_t>(CellState::Free)) ++rep.free;
    else if (s == static_cast<uint8_t>(CellState::Occupied)) ++rep.occupied;
    else ++rep.unknown;
  }
  if (report) *report = rep;
  return grid;
}

}  // namespace gridmap
}  // namespace knowbot

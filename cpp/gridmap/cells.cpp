#include "gridmap/cells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace knowbot {
namespace gridmap {

namespace {
/** Boundaries along one axis: the wall lines plus the extent, each gap split into parts in [m, 2m). */
std::vector<double> boundaries(std::vector<double> lines, double lo, double hi, double fallback, double& min_gap) {
  std::sort(lines.begin(), lines.end());
  min_gap = std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < lines.size(); ++k) min_gap = std::min(min_gap, lines[k] - lines[k - 1]);
  if (!std::isfinite(min_gap)) min_gap = fallback;
  std::vector<double> stops;
  stops.push_back(lo);
  for (double l : lines)
    if (l > lo && l < hi) stops.push_back(l);
  stops.push_back(hi);
  std::vector<double> out;
  for (size_t k = 0; k + 1 < stops.size(); ++k) {
    const double g = stops[k + 1] - stops[k];
    const int n = std::max(1, static_cast<int>(std::floor(g / min_gap + 1e-9)));
    for (int q = 0; q < n; ++q) out.push_back(stops[k] + g * q / n);
  }
  out.push_back(hi);
  return out;
}

int locate(const std::vector<double>& b, double x) {
  auto it = std::upper_bound(b.begin(), b.end(), x);
  int k = static_cast<int>(it - b.begin()) - 1;
  if (k < 0 || k >= static_cast<int>(b.size()) - 1) return -1;
  return k;
}
}  // namespace

int CellGrid::cellAt(double col, double row) const {
  double u, v;
  gridFrame(theta, col, row, u, v);
  const int i = locate(us, u), j = locate(vs, v);
  if (i < 0 || j < 0) return -1;
  return index[static_cast<size_t>(i) * nj() + j];
}

CellGrid buildCells(const OccupancyGrid& grid, const WallResult& walls, const CellParams& p) {
  if (p.min_connect_pixels < 1) throw GridMapError("cells: min_connect_pixels must be >= 1");
  CellGrid g;
  g.theta = walls.theta;
  std::vector<double> xs, ys;
  for (const auto& l : walls.lines) (l.axis == 0 ? xs : ys).push_back(l.offset);
  // A tiny margin so that pixel centres on the extent's edge fall inside.
  const double eps = 1e-6;
  const double fallback_x = xs.size() > 1 ? 0 : (walls.u_max - walls.u_min);
  const double fallback_y = ys.size() > 1 ? 0 : (walls.v_max - walls.v_min);
  g.us = boundaries(xs, walls.u_min - eps, walls.u_max + eps, fallback_x, g.x_min);
  g.vs = boundaries(ys, walls.v_min - eps, walls.v_max + eps, fallback_y, g.y_min);

  const int ni = g.ni(), nj = g.nj();
  const int W = grid.frame.width, H = grid.frame.height;
  std::vector<int> counts(static_cast<size_t>(ni) * nj * 4, 0);  // pixels, free, occupied, unknown
  std::vector<int> pix_lin(static_cast<size_t>(W) * H);
  const double c = std::cos(g.theta), s = std::sin(g.theta);
  for (int r = 0; r < H; ++r) {
    for (int col = 0; col < W; ++col) {
      const double pc = col + 0.5, pr = r + 0.5;
      const double u = pc * c + pr * s, v = -pc * s + pr * c;
      int i = locate(g.us, u), j = locate(g.vs, v);
      i = std::clamp(i, 0, ni - 1);
      j = std::clamp(j, 0, nj - 1);
      const size_t lin = static_cast<size_t>(i) * nj + j;
      pix_lin[static_cast<size_t>(r) * W + col] = static_cast<int>(lin);
      int* k = &counts[lin * 4];
      ++k[0];
      ++k[1 + static_cast<int>(grid.at(col, r))];
    }
  }
  g.index.assign(static_cast<size_t>(ni) * nj, -1);
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < nj; ++j) {
      const size_t lin = static_cast<size_t>(i) * nj + j;
      if (counts[lin * 4] == 0) continue;
      Cell cell;
      cell.id = static_cast<int>(g.cells.size());
      cell.i = i;
      cell.j = j;
      cell.u0 = g.us[i]; cell.u1 = g.us[i + 1];
      cell.v0 = g.vs[j]; cell.v1 = g.vs[j + 1];
      cell.pixels = counts[lin * 4];
      cell.free = counts[lin * 4 + 1];
      cell.occupied = counts[lin * 4 + 2];
      cell.unknown = counts[lin * 4 + 3];
      g.index[lin] = cell.id;
      g.cells.push_back(cell);
    }
  g.pixel_cell.resize(pix_lin.size());
  for (size_t k = 0; k < pix_lin.size(); ++k) g.pixel_cell[k] = g.index[pix_lin[k]];

  // Connect: free pixel pairs (4-neighbours) across the border of two grid-adjacent cells.
  std::unordered_map<long long, int> pairs;
  const long long n = static_cast<long long>(g.cells.size());
  auto add = [&](int a, int b) {
    if (a == b) return;
    const Cell &ca = g.cells[a], &cb = g.cells[b];
    if (std::abs(ca.i - cb.i) + std::abs(ca.j - cb.j) != 1) return;
    if (a > b) std::swap(a, b);
    ++pairs[static_cast<long long>(a) * n + b];
  };
  for (int r = 0; r < H; ++r)
    for (int col = 0; col < W; ++col) {
      if (grid.at(col, r) != CellState::Free) continue;
      const int a = g.pixel_cell[static_cast<size_t>(r) * W + col];
      if (col + 1 < W && grid.at(col + 1, r) == CellState::Free) add(a, g.pixel_cell[static_cast<size_t>(r) * W + col + 1]);
      if (r + 1 < H && grid.at(col, r + 1) == CellState::Free) add(a, g.pixel_cell[static_cast<size_t>(r + 1) * W + col]);
    }
  std::vector<std::pair<long long, int>> sorted(pairs.begin(), pairs.end());
  std::sort(sorted.begin(), sorted.end());
  for (const auto& kv : sorted) {
    if (kv.second < p.min_connect_pixels) continue;
    g.connect.push_back({static_cast<int>(kv.first / n), static_cast<int>(kv.first % n)});
    g.connect_width.push_back(kv.second);
  }
  return g;
}

}  // namespace gridmap
}  // namespace knowbot

#include "gridmap/topology.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <queue>

namespace knowbot {
namespace gridmap {

namespace {

/** The entrance of an area from a pixel on its border: the most open pixel at geodesic depth `depth`. */
int entrancePixel(const AreaResult& a, int W, int H, int start, int area, int depth) {
  std::map<int, int> seen;
  std::deque<int> qu{start};
  seen[start] = 0;
  int best = start, best_d = 0;
  while (!qu.empty()) {
    const int p = qu.front();
    qu.pop_front();
    const int d = seen[p];
    if (d > best_d || (d == best_d && a.distance[p] > a.distance[best])) { best = p; best_d = d; }
    if (d >= depth) continue;
    const int c = p % W, r = p / W;
    const int nb[4] = {c > 0 ? p - 1 : -1, c + 1 < W ? p + 1 : -1, r > 0 ? p - W : -1, r + 1 < H ? p + W : -1};
    for (int n : nb)
      if (n >= 0 && a.labels[n] == area && !seen.count(n)) {
        seen[n] = d + 1;
        qu.push_back(n);
      }
  }
  return best;
}

}  // namespace

std::vector<int> TopoGraph::shortestPath(int from, int to, double* length) const {
  const int n = static_cast<int>(nodes.size());
  if (from < 0 || to < 0 || from >= n || to >= n) throw GridMapError("shortestPath: node id out of range");
  std::vector<std::vector<std::pair<int, double>>> adj(n);
  for (const auto& e : edges) {
    adj[e.a].push_back({e.b, e.length});
    adj[e.b].push_back({e.a, e.length});
  }
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> prev(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  dist[from] = 0;
  pq.push({0, from});
  while (!pq.empty()) {
    auto [d, u] = pq.top();
    pq.pop();
    if (d > dist[u]) continue;
    if (u == to) break;
    for (auto [v, w] : adj[u])
      if (d + w < dist[v]) {
        dist[v] = d + w;
        prev[v] = u;
        pq.push({dist[v], v});
      }
  }
  if (!std::isfinite(dist[to])) {
    if (length) *length = std::numeric_limits<double>::infinity();
    return {};
  }
  std::vector<int> path;
  for (int v = to; v >= 0; v = prev[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  if (length) *length = dist[to];
  return path;
}

TopoGraph buildGraph(const OccupancyGrid& grid, const AreaResult& ar, const CellGrid& cells,
                     const std::vector<DoorSpec>& doors, const GraphParams& p) {
  if (!(p.entrance_offset > 0) || !(p.door_search > 0) || p.min_passage_pixels < 1)
    throw GridMapError("graph: entrance_offset and door_search must be > 0, min_passage_pixels >= 1");
  const int W = grid.frame.width, H = grid.frame.height;
  TopoGraph g;
  auto addNode = [&](const std::string& kind, int area, int area_b, int door, double col, double row) {
    TopoNode nd;
    nd.id = static_cast<int>(g.nodes.size());
    nd.kind = kind;
    nd.area = area;
    nd.area_b = area_b;
    nd.door = door;
    nd.col = col;
    nd.row = row;
    nd.cell = cells.cellAt(col, row);
    g.nodes.push_back(nd);
    return nd.id;
  };
  auto addEdge = [&](int a, int b, const std::string& beh) {
    const double l = std::hypot(g.nodes[a].col - g.nodes[b].col, g.nodes[a].row - g.nodes[b].row);
    g.edges.push_back({a, b, beh, l});
  };
  const int depth = static_cast<int>(std::lround(p.entrance_offset));
  auto connectSide = [&](int hub, int area, int border_pixel, const std::string& beh) {
    const int e = entrancePixel(ar, W, H, border_pixel, area, depth);
    const int en = addNode("entrance", area, 0, -1, e % W + 0.5, e / W + 0.5);
    addEdge(hub, en, beh);
    addEdge(en, g.area_node[area], "navigate");
  };

  g.area_node.assign(ar.areas.size() + 1, -1);
  for (const auto& a : ar.areas) g.area_node[a.id] = addNode("area", a.id, 0, -1, a.peak_col, a.peak_row);

  // Doors: the areas on each side along the door's normal. Only a door that joins two areas (free space
  // of a different area on each side) is a location; the other entries (a window in an outer wall, a
  // door inside one area) stay barriers of the segmentation but get no node and no edge.
  for (size_t k = 0; k < doors.size(); ++k) {
    const DoorSpec& d = doors[k];
    const double a = d.theta - grid.frame.origin_theta;
    const double nc = std::cos(a), nr = -std::sin(a);
    int side_area[2] = {0, 0}, side_pix[2] = {-1, -1};
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? 1.0 : -1.0;
      for (double t = 1; t <= p.door_search && !side_area[s]; t += 0.5) {
        const int c = static_cast<int>(std::floor(d.col + sign * nc * t)), r = static_cast<int>(std::floor(d.row + sign * nr * t));
        if (c < 0 || r < 0 || c >= W || r >= H) break;
        const int lab = ar.labels[static_cast<size_t>(r) * W + c];
        if (lab) { side_area[s] = lab; side_pix[s] = r * W + c; }
      }
    }
    if (!side_area[0] || !side_area[1] || side_area[0] == side_area[1]) continue;
    const int dn = addNode("door", side_area[0], side_area[1], static_cast<int>(k), d.col, d.row);
    for (int s = 0; s < 2; ++s) connectSide(dn, side_area[s], side_pix[s], "cross_door");
  }

  // Passages: where two areas touch directly, one node per connected stretch of their border.
  std::map<std::pair<int, int>, std::vector<int>> border;  // (a<b) -> pixels of a next to b
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const int i = r * W + c;
      const int a = ar.labels[i];
      if (!a) continue;
      const int nb[2] = {c + 1 < W ? i + 1 : -1, r + 1 < H ? i + W : -1};
      for (int n : nb) {
        if (n < 0) continue;
        const int b = ar.labels[n];
        if (!b || b == a) continue;
        border[{std::min(a, b), std::max(a, b)}].push_back(a < b ? i : n);
      }
    }
  for (auto& kv : border) {
    std::vector<int>& px = kv.second;
    std::sort(px.begin(), px.end());
    px.erase(std::unique(px.begin(), px.end()), px.end());
    std::vector<char> used(px.size(), 0);
    for (size_t s = 0; s < px.size(); ++s) {
      if (used[s]) continue;
      // Connected stretch (8-connected) of border pixels.
      std::vector<size_t> stretch{s};
      used[s] = 1;
      for (size_t k = 0; k < stretch.size(); ++k) {
        const int pc = px[stretch[k]] % W, pr = px[stretch[k]] / W;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int n = (pr + dr) * W + (pc + dc);
            auto it = std::lower_bound(px.begin(), px.end(), n);
            if (it != px.end() && *it == n) {
              const size_t idx = static_cast<size_t>(it - px.begin());
              if (!used[idx]) { used[idx] = 1; stretch.push_back(idx); }
            }
          }
      }
      if (static_cast<int>(stretch.size()) < p.min_passage_pixels) continue;
      int best = px[stretch[0]];
      for (size_t idx : stretch)
        if (ar.distance[px[idx]] > ar.distance[best]) best = px[idx];
      // The matching pixel on the other side.
      const int a = kv.first.first, b = kv.first.second;
      const int bc = best % W, br = best / W;
      int other = -1;
      const int cand[4] = {bc + 1 < W ? best + 1 : -1, br + 1 < H ? best + W : -1, bc > 0 ? best - 1 : -1, br > 0 ? best - W : -1};
      for (int n : cand)
        if (n >= 0 && ar.labels[n] == b) { other = n; break; }
      if (other < 0) continue;
      const double col = 0.5 * ((best % W) + (other % W)) + 0.5, row = 0.5 * ((best / W) + (other / W)) + 0.5;
      const int pn = addNode("passage", a, b, -1, col, row);
      connectSide(pn, a, best, "cross_passage");
      connectSide(pn, b, other, "cross_passage");
    }
  }
  return g;
}

}  // namespace gridmap
}  // namespace knowbot

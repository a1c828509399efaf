// Unit tests of cpp/gridmap on small synthetic maps whose walls, cells, areas and graph are known.
#include <array>
#include <cmath>
#include <limits>
#include <cstdio>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "gridmap/areas.hpp"
#include "gridmap/builder.hpp"

using namespace knowbot::gridmap;

static int failures = 0;
static int checks = 0;
#define CHECK(cond)                                                              \
  do {                                                                           \
    ++checks;                                                                    \
    if (!(cond)) {                                                               \
      ++failures;                                                                \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                            \
  } while (0)

constexpr double kPi = 3.14159265358979323846;

/** Two rooms 80 x 80 px side by side, 2-px walls, a 16-px gap in the middle wall, unknown outside. */
GrayImage twoRooms(double rotate_deg = 0) {
  const int W = 240, H = 160;
  GrayImage g;
  g.width = W;
  g.height = H;
  g.pixels.assign(W * H, 192);
  const double a = rotate_deg * kPi / 180, c = std::cos(a), s = std::sin(a);
  const double cx = W / 2.0, cy = H / 2.0;
  for (int r = 0; r < H; ++r)
    for (int col = 0; col < W; ++col) {
      // Sample the unrotated layout at the inversely rotated point.
      const double x = col + 0.5 - cx, y = r + 0.5 - cy;
      const double ux = c * x + s * y + 81, uy = -s * x + c * y + 41;  // layout coords: 0..162 x 0..82
      if (ux < 0 || uy < 0 || ux >= 164 || uy >= 84) continue;
      const bool outer = ux < 2 || ux >= 162 || uy < 2 || uy >= 82;
      const bool middle = ux >= 81 && ux < 83 && !(uy >= 34 && uy < 50);
      g.pixels[r * W + col] = (outer || middle) ? 0 : 255;
    }
  return g;
}

/** nx x ny rooms of rw x rh px with t-px walls (free 255, walls 0, unknown 192 outside), the layout
 *  rotated by rotate_deg counter-clockwise on the image about the image centre. With doors, every inner
 *  wall between two rooms has an 18-px opening in its middle. */
GrayImage roomGrid(int nx, int ny, int rw, int rh, int t, double rotate_deg, bool doors) {
  const double lw = nx * (rw + t) + t, lh = ny * (rh + t) + t;  // layout size
  const double a = rotate_deg * kPi / 180, c = std::cos(a), s = std::sin(a);
  GrayImage g;
  g.width = static_cast<int>(std::ceil(std::fabs(lw * c) + std::fabs(lh * s))) + 20;
  g.height = static_cast<int>(std::ceil(std::fabs(lw * s) + std::fabs(lh * c))) + 20;
  g.pixels.assign(static_cast<size_t>(g.width) * g.height, 192);
  for (int r = 0; r < g.height; ++r)
    for (int col = 0; col < g.width; ++col) {
      // Sample the unrotated layout at the inversely rotated point (rows grow downwards).
      const double x = col + 0.5 - g.width / 2.0, y = r + 0.5 - g.height / 2.0;
      const double ux = c * x - s * y + lw / 2, uy = s * x + c * y + lh / 2;
      if (ux < 0 || uy < 0 || ux >= lw || uy >= lh) continue;
      const double mx = std::fmod(ux, rw + t), my = std::fmod(uy, rh + t);
      bool wall = mx < t || my < t;
      if (doors && wall && ux >= t && uy >= t && ux < lw - t && uy < lh - t) {
        if (mx < t && std::fabs(my - t - rh / 2.0) < 9) wall = false;
        if (my < t && std::fabs(mx - t - rw / 2.0) < 9) wall = false;
      }
      g.pixels[static_cast<size_t>(r) * g.width + col] = wall ? 0 : 255;
    }
  return g;
}

BuildInput inputFor(const GrayImage& img) {
  BuildInput in;
  in.image = img;
  in.frame.width = img.width;
  in.frame.height = img.height;
  in.frame.resolution = 0.05;
  return in;
}

void testClassify() {
  GrayImage g;
  g.width = 4;
  g.height = 1;
  g.pixels = {255, 192, 0, 240};
  // Histogram peaks need a share of the image: use a larger image with the same greys.
  GrayImage big;
  big.width = 100;
  big.height = 10;
  for (int k = 0; k < 1000; ++k) big.pixels.push_back(k < 500 ? 255 : (k < 900 ? 192 : (k < 950 ? 0 : (k < 975 ? 240 : 100))));
  MapFrame f;
  f.width = 100;
  f.height = 10;
  ClassifyReport rep;
  OccupancyGrid grid = classify(big, f, ClassifyParams{}, &rep);
  CHECK(rep.free_value == 255);
  CHECK(rep.unknown_value == 192);
  CHECK(rep.free == 525);     // 255 and the near-white anti-aliasing 240
  CHECK(rep.unknown == 400);  // exactly the unknown grey
  CHECK(rep.occupied == 75);  // black and the dark grey 100
  ClassifyParams ros;
  ros.mode = "trinary";
  ros.free_thresh = 0.196;
  grid = classify(big, f, ros, &rep);
  CHECK(rep.free == 525);
  CHECK(rep.occupied == 50);  // p(100) = 0.61 < 0.65: unknown in ROS terms; p(0) = 1
  CHECK(rep.unknown == 425);
  bool threw = false;
  try {
    ClassifyParams bad;
    bad.mode = "nonsense";
    classify(big, f, bad);
  } catch (const GridMapError&) {
    threw = true;
  }
  CHECK(threw);
  (void)g;
}

void testFrame() {
  MapFrame f;
  f.width = 100;
  f.height = 50;
  f.resolution = 0.1;
  f.origin_x = -2;
  f.origin_y = 3;
  auto w = f.toWorld(0, 50);  // lower-left corner of the image
  CHECK(std::fabs(w[0] + 2) < 1e-9 && std::fabs(w[1] - 3) < 1e-9);
  f.origin_theta = 0.3;
  auto p = f.toPixel(f.toWorld(12.5, 7.25)[0], f.toWorld(12.5, 7.25)[1]);
  CHECK(std::fabs(p[0] - 12.5) < 1e-9 && std::fabs(p[1] - 7.25) < 1e-9);
}

void testWallsCellsAreasGraph() {
  const GrayImage img = twoRooms();
  BuildInput in = inputFor(img);
  in.automatic = true;
  GridMapBuilder b;
  SemanticMapResult r = b.build(in);
  CHECK(std::fabs(r.walls.theta) < 0.002);
  // Walls (centre lines, pixel frame): cols 40, 121, 202 (axis 0) and rows 40, 122 (axis 1).
  std::vector<double> xs, ys;
  for (const auto& l : r.walls.lines) (l.axis == 0 ? xs : ys).push_back(l.offset);
  auto near = [](const std::vector<double>& v, double x) {
    for (double o : v)
      if (std::fabs(o - x) <= 1.5) return true;
    return false;
  };
  CHECK(xs.size() == 3);
  CHECK(near(xs, 40) && near(xs, 121) && near(xs, 202));
  CHECK(ys.size() == 2);
  CHECK(near(ys, 40) && near(ys, 122));
  // Every cell between x_min * y_min and 2 x_min * 2 y_min (border cells may be smaller).
  const double xm = r.cells.x_min, ym = r.cells.y_min;
  CHECK(xm >= 8 && ym >= 8);
  int interior = 0;
  for (const Cell& c : r.cells.cells) {
    const double w = c.u1 - c.u0, h = c.v1 - c.v0;
    CHECK(w < 2 * xm + 1e-6 && h < 2 * ym + 1e-6);
    if (c.u0 > 38 && c.u1 < 202 && c.v0 > 38 && c.v1 < 122) {
      ++interior;
      CHECK(w >= xm - 1e-6 && h >= ym - 1e-6);
    }
  }
  CHECK(interior > 0);
  // Pixel counts add up.
  long long total = 0;
  for (const Cell& c : r.cells.cells) total += c.pixels;
  CHECK(total == 240LL * 160);
  // Connect: symmetric pairs of grid-adjacent cells, never across the closed part of the middle wall.
  CHECK(!r.cells.connect.empty());
  for (auto [a, bb] : r.cells.connect) {
    const Cell &ca = r.cells.cells[a], &cb = r.cells.cells[bb];
    CHECK(std::abs(ca.i - cb.i) + std::abs(ca.j - cb.j) == 1);
    CHECK(ca.free > 0 && cb.free > 0);
  }
  // Areas: the two rooms.
  CHECK(r.areas.areas.size() == 2);
  const int left = r.areas.labels[80 * 240 + 70], right = r.areas.labels[80 * 240 + 170];
  CHECK(left != 0 && right != 0 && left != right);
  // Graph: 2 area nodes, 1 passage, 2 entrances; 4 edges.
  int n_area = 0, n_pass = 0, n_ent = 0;
  for (const auto& n : r.graph.nodes) {
    n_area += n.kind == "area";
    n_pass += n.kind == "passage";
    n_ent += n.kind == "entrance";
  }
  CHECK(n_area == 2 && n_pass == 1 && n_ent == 2);
  CHECK(r.graph.edges.size() == 4);
  for (const auto& n : r.graph.nodes)
    if (n.kind == "passage") CHECK(std::fabs(n.col - 120) <= 2 && std::fabs(n.row - 80) <= 4);
  // Shortest path between a cell of each room: area, entrance, passage, entrance, area.
  const int ca = r.cells.pixel_cell[80 * 240 + 60], cb = r.cells.pixel_cell[80 * 240 + 180];
  double len = 0;
  auto path = r.pathBetweenCells(ca, cb, &len);
  CHECK(path.size() == 5);
  if (path.size() == 5) {
    CHECK(r.graph.nodes[path[0]].kind == "area" && r.graph.nodes[path[2]].kind == "passage");
    CHECK(len > 80 && len < 200);
  }
  // Same room: a single node.
  CHECK(r.pathBetweenCells(ca, r.cells.pixel_cell[70 * 240 + 70]).size() == 1);
}

// Two rooms open onto a corridor across their whole width but for the stubs of their walls (as in lab_c):
// the mouths (44 px) are wider than the corridor (38 px), so a flood from the tags alone gives the
// corridor's ends to the rooms; the wall openings (gaps between the wall pieces on the line of the rooms'
// front) close the rooms, and the corridor stays with its own tag.
void testWallOpeningsCloseRooms() {
  OccupancyGrid g;
  g.frame.width = 150;
  g.frame.height = 102;
  g.data.assign(150 * 102, static_cast<uint8_t>(CellState::Free));
  auto occ = [&](int c0, int c1, int r0, int r1) {
    for (int r = r0; r < r1; ++r)
      for (int c = c0; c < c1; ++c) g.data[r * 150 + c] = static_cast<uint8_t>(CellState::Occupied);
  };
  occ(0, 150, 0, 2), occ(0, 150, 100, 102), occ(0, 2, 0, 102), occ(148, 150, 0, 102);  // outer walls
  occ(70, 72, 40, 100);                                                                   // the rooms' divider
  occ(2, 14, 40, 42), occ(58, 82, 40, 42), occ(126, 148, 40, 42);                        // front stubs
  WallResult w;
  w.theta = 0;
  w.u_min = 0, w.u_max = 150, w.v_min = 0, w.v_max = 102;
  WallLine front, divider;
  front.axis = 1, front.offset = 40.5;
  divider.axis = 0, divider.offset = 70.5;
  w.lines = {front, divider};
  AreaParams p;
  p.max_opening = 60;
  const std::vector<uint8_t> open = wallOpenings(g, w, p);
  CHECK(open[40 * 150 + 36] == 1 && open[40 * 150 + 104] == 1);  // the two mouths
  CHECK(open[20 * 150 + 75] == 0 && open[70 * 150 + 36] == 0);
  int n_open = 0;
  for (uint8_t v : open) n_open += v;
  CHECK(n_open >= 88 && n_open <= 100);  // 44 px each, and the joins to the stubs
  const std::vector<RoomTag> tags = {{75.5, 20.5}, {36.5, 70.5}, {110.5, 70.5}};  // corridor, A, B
  const AreaResult tagged = segmentAreas(g, tags, {}, false, p, &w);
  CHECK(tagged.areas.size() == 3);
  const int corridor = tagged.labels[20 * 150 + 75], a = tagged.labels[70 * 150 + 36], b = tagged.labels[70 * 150 + 110];
  CHECK(corridor == 1 && a == 2 && b == 3);
  for (int c : {4, 20, 36, 75, 110, 130, 145}) CHECK(tagged.labels[20 * 150 + c] == corridor && tagged.labels[38 * 150 + c] == corridor);
  for (int c : {20, 36, 50}) CHECK(tagged.labels[44 * 150 + c] == a);
  for (int c : {90, 110, 120}) CHECK(tagged.labels[44 * 150 + c] == b);
  // Without the openings (max_opening 0) the rooms take the corridor's ends.
  AreaParams p0 = p;
  p0.max_opening = 0;
  const AreaResult plain = segmentAreas(g, tags, {}, false, p0, &w);
  CHECK(plain.labels[38 * 150 + 36] != plain.labels[20 * 150 + 75] || plain.labels[38 * 150 + 110] != plain.labels[20 * 150 + 75]);
}

/** An occupancy grid W x H px, free inside, with the given rectangles [c0, c1) x [r0, r1) occupied. */
OccupancyGrid gridWith(int W, int H, const std::vector<std::array<int, 4>>& walls) {
  OccupancyGrid g;
  g.frame.width = W;
  g.frame.height = H;
  g.data.assign(static_cast<size_t>(W) * H, static_cast<uint8_t>(CellState::Free));
  for (const auto& w : walls)
    for (int r = w[2]; r < w[3]; ++r)
      for (int c = w[0]; c < w[1]; ++c) g.data[static_cast<size_t>(r) * W + c] = static_cast<uint8_t>(CellState::Occupied);
  return g;
}

// A corridor 20 px wide between two rows of cubicles whose mouths (42-52 px) are wider than the corridor,
// the cubicles' dividers aligned across it (so the lines of the dividers cross the corridor: lines of aligned
// walls, as in lab_a), and a hall at its end where the corridor's only tag stands. The openings cut the
// corridor into three untagged pieces: they must go back to the hall's tag across the lines, not to the
// cubicles through their mouths; each cubicle stays its own area, closed at its mouth.
void testCorridorBetweenCubicles() {
  const int W = 262, H = 104;
  std::vector<std::array<int, 4>> walls = {{0, W, 0, 2}, {0, W, 102, H}, {0, 2, 0, H}, {260, W, 0, H},  // outer
                                           {198, 200, 0, 42}, {198, 200, 62, H}};                        // hall's wall
  for (int r0 : {0, 64}) {  // the two rows of cubicles: dividers and the stubs of their front walls
    const int r1 = r0 + 40, front = r0 == 0 ? 40 : 62;
    walls.push_back({70, 72, r0, r1});
    walls.push_back({130, 132, r0, r1});
    for (const auto& s : std::vector<std::array<int, 2>>{{2, 10}, {62, 80}, {122, 140}, {190, 198}})
      walls.push_back({s[0], s[1], front, front + 2});
  }
  const OccupancyGrid g = gridWith(W, H, walls);
  WallResult w;
  w.theta = 0;
  w.u_min = 0, w.u_max = W, w.v_min = 0, w.v_max = H;
  for (double off : {40.5, 62.5}) {
    WallLine l;
    l.axis = 1, l.offset = off;
    w.lines.push_back(l);
  }
  for (double off : {70.5, 130.5, 198.5}) {
    WallLine l;
    l.axis = 0, l.offset = off;
    w.lines.push_back(l);
  }
  AreaParams p;
  p.max_opening = 60;
  const std::vector<uint8_t> open = wallOpenings(g, w, p);
  CHECK(open[40 * W + 36] == 1 && open[62 * W + 101] == 1);  // cubicle mouths
  CHECK(open[52 * W + 70] == 1 || open[52 * W + 71] == 1);   // a line of dividers across the corridor
  CHECK(open[52 * W + 198] == 1 || open[52 * W + 199] == 1); // the corridor's end at the hall
  const std::vector<RoomTag> tags = {{230.5, 52.5}, {36.5, 21.5}, {101.5, 21.5}, {165.5, 21.5},
                                     {36.5, 83.5}, {101.5, 83.5}, {165.5, 83.5}};
  const AreaResult a = segmentAreas(g, tags, {}, false, p, &w);
  CHECK(a.areas.size() == 7);
  for (int c : {5, 36, 100, 165, 195, 230}) CHECK(a.labels[52 * W + c] == 1);  // corridor and hall: one area
  for (int c : {20, 36, 50}) CHECK(a.labels[38 * W + c] == 2 && a.labels[66 * W + c] == 5);  // inside the mouths
  for (int c : {20, 36, 101, 165}) CHECK(a.labels[44 * W + c] == 1 && a.labels[60 * W + c] == 1);
  for (int k = 1; k <= 6; ++k) CHECK(a.labels[static_cast<int>(tags[k].row) * W + static_cast<int>(tags[k].col)] == k + 1);
  // The rule that does it: a passage goes on through its ends. Counting the corridor's sides as much as its
  // ends, the cubicles' mouths (wider than the corridor) win and a cubicle takes the corridor.
  AreaParams same = p;
  same.passage_side_weight = 1.0;
  const AreaResult b = segmentAreas(g, tags, {}, false, same, &w);
  CHECK(b.labels[52 * W + 100] != 1);
  bool threw = false;
  try {
    same.passage_side_weight = 0;
    segmentAreas(g, tags, {}, false, same, &w);
  } catch (const GridMapError& e) {
    threw = std::string(e.what()).find("passage_side_weight") != std::string::npos;
  }
  CHECK(threw);
}

// Furniture (as in the ipa `_furnitures` maps): a meeting room 8 x 5 m (0.05 m/px) with a table drawn as a ring
// of legs and chairs (5 x 5 px blobs, above speck_area) and two solid desks in the middle, clear of the walls.
// The blobs' gaps are door-like saddles between the maxima inside the ring and around it, so without the
// furniture rule automatic mode splits the room; with it the room is one area and the blobs stay out of it
// (not free). Beside it, a second room halved by a free-standing wall (not joined to the walls, but longer
// than furniture_size) with 0.5 m gaps at its ends: still two rooms.
void testFurnitureDoesNotSplitRooms() {
  const int W = 330, H = 104;
  std::vector<std::array<int, 4>> walls = {{0, W, 0, 2}, {0, W, 102, H}, {0, 2, 0, H}, {W - 2, W, 0, H},
                                           {162, 164, 0, 44}, {162, 164, 60, H},  // between the rooms, a door
                                           {245, 247, 12, 92}};                   // the free-standing wall
  for (int c = 50; c <= 110; c += 10)  // the ring of legs and chairs around the table
    for (int r : {30, 70}) walls.push_back({c, c + 5, r, r + 5});
  for (int r = 40; r <= 60; r += 10)
    for (int c : {45, 115}) walls.push_back({c, c + 5, r, r + 5});
  walls.push_back({70, 84, 46, 56});  // two desks inside the ring
  walls.push_back({20, 34, 80, 90});
  const OccupancyGrid g = gridWith(W, H, walls);
  AreaParams p;  // defaults: furniture_size 20 px (1 m at 0.05 m/px)
  const AreaResult a = segmentAreas(g, {}, {}, true, p);
  const int room = a.labels[20 * W + 80];
  CHECK(room != 0);
  for (const auto& rc : std::vector<std::array<int, 2>>{{50, 60}, {50, 100}, {10, 10}, {95, 150}, {37, 52}, {62, 77}})
    CHECK(a.labels[rc[0] * W + rc[1]] == room);
  CHECK(a.labels[32 * W + 52] == 0 && a.labels[50 * W + 75] == 0);  // areas.png contract: obstacles in no area
  const int left = a.labels[50 * W + 200], right = a.labels[50 * W + 290];
  CHECK(left != 0 && right != 0 && left != right && left != room && right != room);
  CHECK(a.areas.size() == 3);
  // The rule that does it: with furniture_size 0, the table's ring splits the room.
  AreaParams off = p;
  off.furniture_size = 0;
  const AreaResult b = segmentAreas(g, {}, {}, true, off);
  CHECK(b.areas.size() > 3);
  CHECK(b.labels[50 * W + 60] != b.labels[20 * W + 80]);
  bool threw = false;
  try {
    off.furniture_size = -1;
    segmentAreas(g, {}, {}, true, off);
  } catch (const GridMapError& e) {
    threw = std::string(e.what()).find("furniture_size") != std::string::npos;
  }
  CHECK(threw);
  // Lengths are rounded to pixels: infinite or absurd ones are refused, not cast (undefined behaviour).
  for (double bad : {std::numeric_limits<double>::infinity(), 1e300, std::nan("")}) {
    AreaParams q = p;
    q.min_wall_piece = bad;
    bool refused = false;
    try {
      segmentAreas(g, {}, {}, true, q);
    } catch (const GridMapError&) {
      refused = true;
    }
    CHECK(refused);
  }
}

// A wall that ends on a wall line, poking through the thickness of the wall the line runs along, supports the
// openings on both sides of it (two doors beside a divider, as in lab_a); the probe is metric (min_wall_piece),
// so the same layout gives the same doors at 0.05 and at 0.025 m/px.
void testWallEndingOnLineIsMetric() {
  for (int s : {1, 2}) {  // pixels per 0.05 m
    const int W = 80 * s, H = 70 * s;
    // Outer walls; the rooms' front wall 0.2 m thick at y 2.0-2.2 m with doors at x 1.5-2.4 and 2.5-3.4 m;
    // the divider (0.1 m) between the two rooms from the top to the front wall's far face.
    const OccupancyGrid g = gridWith(W, H, {{0, W, 0, 2 * s}, {0, W, H - 2 * s, H}, {0, 2 * s, 0, H}, {W - 2 * s, W, 0, H},
                                            {0, 30 * s, 40 * s, 44 * s}, {68 * s, W, 40 * s, 44 * s},
                                            {48 * s, 50 * s, 0, 44 * s}});
    WallResult w;
    w.theta = 0;
    w.u_min = 0, w.u_max = W, w.v_min = 0, w.v_max = H;
    WallLine front;
    front.axis = 1, front.offset = 40 * s + 0.5;
    w.lines = {front};
    AreaParams p;
    p.max_opening = 60.0 * s;
    p.opening_band = 1.0 * s;
    p.min_wall_piece = 8.0 * s;
    const std::vector<uint8_t> open = wallOpenings(g, w, p);
    CHECK(open[40 * s * W + 39 * s] == 1 && open[40 * s * W + 58 * s] == 1);  // both doors
    int n = 0;
    for (uint8_t v : open) n += v;
    CHECK(n >= 36 * s && n <= 44 * s);  // 18 x s px each (and the joins)
  }
}

void testTagsAndDoors() {
  const GrayImage img = twoRooms();
  BuildInput in = inputFor(img);
  in.tags = {{170.5, 80.5}, {60.5, 60.5}};  // right room first
  DoorSpec door;
  door.col = 120;
  door.row = 80;
  door.theta = 0;  // passage along +x
  door.width = 16;
  in.doors = {door};
  SemanticMapResult r = GridMapBuilder().build(in);
  CHECK(r.areas.areas.size() == 2);
  CHECK(r.areas.areas[0].tag == 0 && r.areas.areas[1].tag == 1);
  CHECK(r.areas.labels[80 * 240 + 170] == 1 && r.areas.labels[80 * 240 + 60] == 2);
  int n_door = 0, n_pass = 0;
  for (const auto& n : r.graph.nodes) {
    n_door += n.kind == "door";
    n_pass += n.kind == "passage";
  }
  CHECK(n_door == 1 && n_pass == 0);
  bool cross = false;
  for (const auto& e : r.graph.edges) cross |= e.behaviour == "cross_door";
  CHECK(cross);
  // A tag inside a wall is an error.
  in.tags = {{39.5, 80.5}};
  bool threw = false;
  try {
    GridMapBuilder().build(in);
  } catch (const GridMapError& e) {
    threw = std::string(e.what()).find("room tag 0") != std::string::npos;
  }
  CHECK(threw);
}

void testDoorsThatJoinNoAreas() {
  // A real door in the gap, a window in the outer left wall (unknown outside) and a door entry in the
  // middle of the left room: only the door that joins the two rooms is a node.
  const GrayImage img = twoRooms();
  BuildInput in = inputFor(img);
  in.tags = {{170.5, 80.5}, {60.5, 60.5}};
  DoorSpec door{120, 80, 0, 16}, window{40, 60, 0, 16}, inside{80.5, 100.5, 0, 10};
  in.doors = {window, door, inside};
  SemanticMapResult r = GridMapBuilder().build(in);
  CHECK(r.areas.areas.size() == 2);
  int n_door = 0;
  for (const auto& n : r.graph.nodes)
    if (n.kind == "door") {
      ++n_door;
      CHECK(n.door == 1);
      CHECK(n.area != 0 && n.area_b != 0 && n.area != n.area_b);
    }
  CHECK(n_door == 1);
  // area - entrance - door - entrance - area: four edges, two of them cross the door.
  int cross = 0;
  for (const auto& e : r.graph.edges) cross += e.behaviour == "cross_door";
  CHECK(r.graph.edges.size() == 4 && cross == 2);
  CHECK(r.graph.nodes.size() == 5);
  // The window and the inner entry are still barriers of the segmentation.
  CHECK(r.areas.barrier[60 * 240 + 40] == 1 || r.areas.barrier[60 * 240 + 39] == 1);
  CHECK(r.areas.barrier[100 * 240 + 80] == 1);
  // Without the real door, no door node at all.
  in.doors = {window, inside};
  r = GridMapBuilder().build(in);
  for (const auto& n : r.graph.nodes) CHECK(n.kind != "door");
}

void testRotated() {
  const GrayImage img = twoRooms(30);
  BuildInput in = inputFor(img);
  in.automatic = true;
  SemanticMapResult r = GridMapBuilder().build(in);
  // 30 degrees counter-clockwise on the image is -30 degrees in the pixel frame (rows grow downwards).
  CHECK(std::fabs(std::fabs(r.walls.theta) - kPi / 6) < 0.003);
  CHECK(r.areas.areas.size() == 2);
}

void testThickWalls() {
  // Rooms with 1- to 5-px walls, axis-aligned and rotated: the grid follows the walls. With raw Hough
  // votes, lines crossing the thick walls at a shallow angle (or crossing several walls) outvoted them.
  for (int t : {1, 3, 4, 5})
    for (double deg : {0.0, 17.0, -30.0})
      for (int layout = 0; layout < 2; ++layout) {
        const GrayImage img = layout == 0 ? roomGrid(1, 1, 100, 80, t, deg, false) : roomGrid(3, 2, 90, 70, t, deg, true);
        const OccupancyGrid grid = classify(img, inputFor(img).frame, ClassifyParams{});
        const WallResult w = detectWalls(grid, WallParams{});
        // Counter-clockwise on the image is clockwise in the pixel frame (rows grow downwards). The walls
        // of one room are 80-100 px long: their direction is known to a few tenths of a degree.
        const double err = std::fabs(w.theta + deg * kPi / 180);
        if (!(err < 0.5 * kPi / 180)) std::fprintf(stderr, "walls %d px, %g deg, layout %d: theta %.3f deg\n", t, deg, layout, w.theta * 180 / kPi);
        CHECK(err < 0.5 * kPi / 180);
        // With full resolution only, the direction comes from there.
        WallParams full;
        full.scales = {1};
        CHECK(std::fabs(detectWalls(grid, full).theta + deg * kPi / 180) < 0.5 * kPi / 180);
        if (deg == 0.0) {
          CHECK(w.theta == 0.0);  // the middle of the plateau of equally sharp projections
          // A line on every wall, within the wall's thickness (axis 0: columns, axis 1: rows).
          const int nx = layout == 0 ? 1 : 3, ny = layout == 0 ? 1 : 2, rw = layout == 0 ? 100 : 90, rh = layout == 0 ? 80 : 70;
          const double lw = nx * (rw + t) + t, lh = ny * (rh + t) + t;
          const double x0 = (img.width - lw) / 2, y0 = (img.height - lh) / 2;
          for (int axis = 0; axis < 2; ++axis)
            for (int k = 0; k <= (axis == 0 ? nx : ny); ++k) {
              const double centre = (axis == 0 ? x0 + k * (rw + t) : y0 + k * (rh + t)) + t / 2.0;
              bool found = false;
              for (const auto& l : w.lines) found |= l.axis == axis && std::fabs(l.offset - centre) <= t / 2.0 + 1.0;
              CHECK(found);
            }
        }
      }
}

void testObjects() {
  std::vector<std::array<double, 2>> sq = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  CHECK(std::fabs(clippedArea(sq, 1, 3, 1, 3) - 1.0) < 1e-12);
  CHECK(std::fabs(clippedArea(sq, -1, 5, -1, 5) - 4.0) < 1e-12);
  CHECK(clippedArea(sq, 3, 4, 0, 1) == 0.0);
  const GrayImage img = twoRooms();
  BuildInput in = inputFor(img);
  in.automatic = true;
  ObjectSpec o;
  o.col = 60;
  o.row = 60;
  o.theta = 0;
  o.width = 6;
  o.depth = 3;
  in.objects = {o};
  SemanticMapResult r = GridMapBuilder().build(in);
  const ObjectPlacement& pl = r.objects[0];
  CHECK(!pl.cells.empty());
  CHECK(pl.centre_cell == r.cells.pixel_cell[59 * 240 + 59] || pl.centre_cell == r.cells.pixel_cell[60 * 240 + 60]);
  double sum = 0;
  for (double a : pl.overlap) sum += a;
  CHECK(std::fabs(sum - 18.0) < 1e-6);  // the footprint lies wholly inside the map
  CHECK(pl.area_sgm >= 18.0);
  CHECK(pl.width_sgm >= 6 - 1e-9 && pl.depth_sgm >= 3 - 1e-9);
  in.objects[0].width = 0;
  bool threw = false;
  try {
    GridMapBuilder().build(in);
  } catch (const GridMapError&) {
    threw = true;
  }
  CHECK(threw);
}

void testBadMaps() {
  GrayImage unk;
  unk.width = 50;
  unk.height = 50;
  unk.pixels.assign(2500, 192);
  bool threw = false;
  try {
    GridMapBuilder().build(inputFor(unk));
  } catch (const GridMapError& e) {
    threw = std::string(e.what()).find("no free space") != std::string::npos;
  }
  CHECK(threw);
  GrayImage nowall = unk;
  nowall.pixels.assign(2500, 255);
  threw = false;
  try {
    GridMapBuilder().build(inputFor(nowall));
  } catch (const GridMapError& e) {
    threw = std::string(e.what()).find("no occupied") != std::string::npos;
  }
  CHECK(threw);
}

int main() {
  const std::vector<std::pair<const char*, std::function<void()>>> tests = {
      {"classify", testClassify}, {"frame", testFrame}, {"walls_cells_areas_graph", testWallsCellsAreasGraph},
      {"tags_and_doors", testTagsAndDoors}, {"wall_openings_close_rooms", testWallOpeningsCloseRooms},
      {"corridor_between_cubicles", testCorridorBetweenCubicles}, {"furniture_does_not_split_rooms", testFurnitureDoesNotSplitRooms}, {"wall_ending_on_line_is_metric", testWallEndingOnLineIsMetric}, {"doors_that_join_no_areas", testDoorsThatJoinNoAreas}, {"rotated", testRotated},
      {"thick_walls", testThickWalls}, {"objects", testObjects}, {"bad_maps", testBadMaps}};
  for (const auto& [name, fn] : tests) {
    const int before = failures;
    try {
      fn();
    } catch (const std::exception& e) {
      ++failures;
      std::fprintf(stderr, "%s: unexpected exception: %s\n", name, e.what());
    }
    std::printf("%-28s %s\n", name, failures == before ? "ok" : "FAILED");
  }
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}

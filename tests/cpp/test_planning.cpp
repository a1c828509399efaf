// ctest: the OMPL planner on small grids.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "planning/planner.hpp"

static int failures = 0;
#define CHECK(cond)                                                    \
  do {                                                                 \
    if (!(cond)) {                                                     \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                      \
    }                                                                  \
  } while (0)

using namespace knowbot::planning;

// 10 m x 6 m at 0.05 m, a wall at x = 5 m with a 1 m gap at the top
static Grid two_rooms(bool gap) {
  Grid g;
  g.width = 200;
  g.height = 120;
  g.resolution = 0.05;
  g.free.assign(static_cast<std::size_t>(g.width) * g.height, 1);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const bool border = r < 2 || c < 2 || r >= g.height - 2 || c >= g.width - 2;
      const bool wall = c >= 99 && c <= 101 && !(gap && r >= 10 && r < 30);
      if (border || wall) g.free[static_cast<std::size_t>(r) * g.width + c] = 0;
    }
  return g;
}

int main() {
  Planner p(two_rooms(true));
  CHECK(std::fabs(p.clearance(2.5, 3.0) - 2.4) < 0.1);
  CHECK(p.clearance(5.0, 3.0) == 0.0);
  CHECK(p.clearance(-1.0, 3.0) == 0.0);
  PlanRequest r;
  r.start_x = 2.0; r.start_y = 2.0; r.goal_x = 8.0; r.goal_y = 2.0; r.robot_radius = 0.25; r.time_limit = 1.0;
  PlanResult res = p.plan(r);
  CHECK(res.solved && res.status == "exact");
  CHECK(res.path.size() >= 2);
  CHECK(std::fabs(res.path.front().first - 2.0) < 1e-6 && std::fabs(res.path.back().first - 8.0) < 0.06);
  // through the gap near the top (y between 4.5 and 5.5 m): longer than the straight line
  CHECK(res.length > 6.5);
  bool through_gap = false;
  for (auto& q : res.path) {
    CHECK(p.valid(q.first, q.second, 0.25));
    if (std::fabs(q.first - 5.0) < 0.3 && q.second > 4.4) through_gap = true;
  }
  CHECK(through_gap);
  // a robot wider than the gap cannot pass
  r.robot_radius = 0.6;
  r.time_limit = 0.3;
  CHECK(!p.plan(r).solved);
  // invalid start / goal
  r.robot_radius = 0.25;
  r.start_x = 5.0; r.start_y = 3.0;
  CHECK(p.plan(r).status == "start_invalid");
  r.start_x = 2.0; r.goal_x = 5.0; r.goal_y = 3.0;
  CHECK(p.plan(r).status == "goal_invalid");
  // no gap: no path
  Planner closed(two_rooms(false));
  PlanRequest r2;
  r2.start_x = 2.0; r2.start_y = 2.0; r2.goal_x = 8.0; r2.goal_y = 2.0; r2.time_limit = 0.3;
  CHECK(!closed.plan(r2).solved);
  bool threw = false;
  try {
    Grid bad;
    Planner x(bad);
  } catch (const PlanningError&) {
    threw = true;
  }
  CHECK(threw);
  r2.planner = "nope";
  threw = false;
  try {
    closed.plan(r2);
  } catch (const PlanningError&) {
    threw = true;
  }
  CHECK(threw);
  if (failures) std::fprintf(stderr, "%d failures\n", failures);
  else std::printf("planning: all checks passed\n");
  return failures ? EXIT_FAILURE : EXIT_SUCCESS;
}

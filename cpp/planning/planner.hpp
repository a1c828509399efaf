// knowbot::planning: collision-free paths for a disc robot on an occupancy grid, with OMPL.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace knowbot::planning {

struct PlanningError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A grid: row-major, row 0 at the top (image convention), 1 = free, 0 = not free (occupied or unknown).
struct Grid {
  int width = 0, height = 0;
  double resolution = 0.05;            // metres per cell
  double origin_x = 0.0, origin_y = 0.0;  // map-frame position of the lower-left corner of cell (height-1, 0)
  std::vector<std::uint8_t> free;
};

struct PlanRequest {
  double start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;
  double robot_radius = 0.25;   // metres: the path keeps this clearance from anything not free
  double time_limit = 0.5;      // seconds for the planner
  std::uint32_t seed = 1;       // OMPL's random seed (set once per process: OMPL's RNG is global)
  std::string planner = "rrtconnect";  // rrtconnect | prm | rrtstar
};

struct PlanResult {
  bool solved = false;
  std::string status;                        // exact | approximate | start_invalid | goal_invalid | timeout
  std::vector<std::pair<double, double>> path;  // map-frame waypoints, start to goal
  double length = 0.0;
  double seconds = 0.0;
};

// Clearance map (metres to the nearest cell that is not free), computed once per grid.
class Planner {
 public:
  explicit Planner(Grid grid);
  PlanResult plan(const PlanRequest& req) const;
  // metres from (x, y) to the nearest non-free cell; 0 outside the grid or on a non-free cell
  double clearance(double x, double y) const;
  bool valid(double x, double y, double radius) const { return clearance(x, y) > radius; }
  const Grid& grid() const { return grid_; }

 private:
  Grid grid_;
  std::vector<float> clearance_;
};

}  // namespace knowbot::planning

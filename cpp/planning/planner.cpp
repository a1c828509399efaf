#include "planning/planner.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <opencv2/imgproc.hpp>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace knowbot::planning {

namespace {
std::once_flag g_ompl_once;
void init_ompl(std::uint32_t seed) {
  std::call_once(g_ompl_once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // DESIGN.md: silence OMPL's console output
    ompl::RNG::setSeed(seed == 0 ? 1 : seed);
  });
}
}  // namespace

Planner::Planner(Grid grid) : grid_(std::move(grid)) {
  if (grid_.width <= 0 || grid_.height <= 0)
    throw PlanningError("the grid is empty");
  if (grid_.free.size() != static_cast<std::size_t>(grid_.width) * grid_.height)
    throw PlanningError("the grid has " + std::to_string(grid_.free.size()) + " cells, not width x height");
  if (!(grid_.resolution > 0) || !std::isfinite(grid_.resolution))
    throw PlanningError("the resolution must be a positive number");
  cv::Mat free(grid_.height, grid_.width, CV_8U, grid_.free.data());
  cv::Mat bin = free > 0;
  cv::Mat dist;
  cv::distanceTransform(bin, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  clearance_.assign(dist.begin<float>(), dist.end<float>());
  for (auto& c : clearance_) c *= static_cast<float>(grid_.resolution);
}

double Planner::clearance(double x, double y) const {
  const double col = (x - grid_.origin_x) / grid_.resolution;
  const double row = grid_.height - (y - grid_.origin_y) / grid_.resolution;
  const int c = static_cast<int>(std::floor(col)), r = static_cast<int>(std::floor(row));
  if (c < 0 || r < 0 || c >= grid_.width || r >= grid_.height) return 0.0;
  return clearance_[static_cast<std::size_t>(r) * grid_.width + c];
}

PlanResult Planner::plan(const PlanRequest& req) const {
  init_ompl(req.seed);
  PlanResult out;
  const auto t0 = std::chrono::steady_clock::now();
  if (!valid(req.start_x, req.start_y, req.robot_radius)) {
    out.status = "start_invalid";
    return out;
  }
  if (!valid(req.goal_x, req.goal_y, req.robot_radius)) {
    out.status = "goal_invalid";
    return out;
  }
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, grid_.origin_x);
  bounds.setHigh(0, grid_.origin_x + grid_.width * grid_.resolution);
  bounds.setLow(1, grid_.origin_y);
  bounds.setHigh(1, grid_.origin_y + grid_.height * grid_.resolution);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const double radius = req.robot_radius;
  ss.setStateValidityChecker([this, radius](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return valid(v->values[0], v->values[1], radius);
  });
  // check motions at half a cell
  ss.getSpaceInformation()->setStateValidityCheckingResolution(
      0.5 * grid_.resolution / space->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  start[0] = req.start_x;
  start[1] = req.start_y;
  goal[0] = req.goal_x;
  goal[1] = req.goal_y;
  ss.setStartAndGoalStates(start, goal, grid_.resolution);
  if (req.planner == "prm")
    ss.setPlanner(std::make_shared<og::PRM>(ss.getSpaceInformation()));
  else if (req.planner == "rrtstar")
    ss.setPlanner(std::make_shared<og::RRTstar>(ss.getSpaceInformation()));
  else if (req.planner == "rrtconnect")
    ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  else
    throw PlanningError("unknown planner '" + req.planner + "' (rrtconnect, prm, rrtstar)");
  const ob::PlannerStatus st = ss.solve(req.time_limit);
  if (st == ob::PlannerStatus::EXACT_SOLUTION) {
    ss.simplifySolution(std::min(0.2, req.time_limit));
    auto& p = ss.getSolutionPath();
    p.interpolate();
    for (std::size_t k = 0; k < p.getStateCount(); ++k) {
      const auto* v = p.getState(k)->as<ob::RealVectorStateSpace::StateType>();
      out.path.emplace_back(v->values[0], v->values[1]);
    }
    out.length = p.length();
    out.solved = true;
    out.status = "exact";
  } else {
    out.status = st == ob::PlannerStatus::APPROXIMATE_SOLUTION ? "approximate" : "timeout";
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace knowbot::planning

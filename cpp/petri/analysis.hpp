// Reachability and coverability (Karp-Miller) analysis of a Petri net, with limits on size and time.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "petri/net.hpp"

namespace knowbot {
namespace petri {

/** \brief Token count standing for "unbounded" (omega) in coverability markings. */
constexpr int64_t kOmega = std::numeric_limits<int64_t>::max();

/** \brief Parameters of `explore`. */
struct ReachOptions {
  int64_t maxStates = 100000;  ///< stop after this many distinct markings (>= 1)
  double maxSeconds = 10.0;    ///< stop after this much time (> 0)
  bool coverability = true;    ///< accelerate to omega when a marking strictly covers an ancestor
  bool keepGraph = false;      ///< return every marking and edge (for small nets and tests)
  int maxDeadlocks = 100;      ///< deadlock markings returned at most (all are counted)
  std::vector<int> goalPlaces; ///< a marking with one of these marked is a goal state
  std::vector<int> failPlaces; ///< a marking with one of these marked is a fail state
};

/** \brief A sparse marking: (place, tokens) for the non-empty places, sorted by place. */
using SparseMarking = std::vector<std::pair<int, int64_t>>;

/** \brief Result of `explore`. */
struct ReachResult {
  int64_t states = 0;                  ///< distinct markings found
  int64_t edges = 0;                   ///< firings explored
  bool complete = false;               ///< the whole graph was explored (no limit hit)
  std::string stopped;                 ///< "" when complete, else "states" or "time"
  bool omega = false;                  ///< some place became unbounded (omega)
  std::vector<int64_t> bounds;         ///< per place: most tokens seen, kOmega if unbounded
  int64_t deadlockCount = 0;           ///< dead markings with no goal or fail place marked
  std::vector<SparseMarking> deadlocks;///< the first `maxDeadlocks` of them
  int64_t goalStates = 0;              ///< markings with a goal place marked
  int64_t failStates = 0;              ///< markings with a fail place marked
  std::vector<int> deadTransitions;    ///< transitions enabled in no explored marking
  std::vector<std::vector<int64_t>> markings;         ///< with keepGraph: every marking (index = state)
  std::vector<std::vector<int64_t>> graph;            ///< with keepGraph: edges (from, transition, to)
  double seconds = 0.0;                ///< time taken
};

/** \brief Breadth-first exploration of the markings reachable from `initial`. Guards are not looked
 *  at: every enabled transition may fire. With coverability, Karp-Miller acceleration makes the
 *  graph finite for nets without inhibitor arcs (an inhibitor arc on an omega place counts as
 *  blocking, an approximation). \throws std::invalid_argument on bad options or marking. */
ReachResult explore(const Net& net, const std::vector<int64_t>& initial, const ReachOptions& options);

}  // namespace petri
}  // namespace knowbot

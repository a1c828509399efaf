// A hierarchy of Petri Net Plans whose actions all finish at once, executed entirely in C++.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "petri/net.hpp"

namespace knowbot {
namespace petri {

/** \brief What a transition's guard is, when it needs no condition checker. */
enum Guard : int {
  kGuardTrue = 0,           ///< no guard, or `A.finished` of an action that finishes at once
  kGuardFalse = 1,          ///< e.g. `A.failed` of an action that finishes at once
  kGuardChildFinished = 2,  ///< `S.finished` of the sub-plan run at input place `guardPlace`
  kGuardChildFailed = 3     ///< `S.failed` of that sub-plan
};

/** \brief Status of a plan instance. */
enum RunStatus : int { kRunning = 0, kGoal = 1, kFail = 2, kDead = 3 };

/** \brief One plan of the hierarchy, compiled: its net, initial marking, sub-plans and terminal places. */
struct Program {
  std::string name;                    ///< plan name (for logs)
  std::shared_ptr<const Net> net;      ///< the net
  std::vector<int64_t> initial;        ///< initial marking, one count per place
  std::vector<int> child;              ///< per place: index of the program run while it is marked, or -1
  std::vector<int> guard;              ///< per transition: a Guard value
  std::vector<int> guardPlace;         ///< per transition: input place read by kGuardChild*, or -1
  std::vector<int> goalPlaces;         ///< places whose marking (>= goalTokens) is the goal
  std::vector<int64_t> goalTokens;     ///< tokens needed per goal place
  std::vector<int> failPlaces;         ///< places whose marking (>= failTokens) is failure
  std::vector<int64_t> failTokens;     ///< tokens needed per fail place
};

/** \brief Executes a hierarchy of programs with the executor's step semantics.
 *
 *  One step of a plan instance: first each running sub-plan instance (in place order) takes one step
 *  (recursively), then the instance's enabled transitions, snapshot in index order, fire one after the
 *  other if still enabled and their guard holds. A sub-plan instance is created when its place becomes
 *  marked (from the initial marking) and dropped when the place empties; it stops stepping once it
 *  reaches a goal or fail place. Fail places are checked before goal places. */
class Machine {
 public:
  /** \brief \throws std::invalid_argument on inconsistent sizes, bad indexes or a cycle of sub-plans. */
  Machine(std::vector<Program> programs, int root);
  ~Machine();
  Machine(const Machine&) = delete;
  Machine& operator=(const Machine&) = delete;

  /** \brief Back to the root's initial marking, no sub-plan running, counters kept. */
  void reset();
  /** \brief One step; returns the number of transitions fired in the whole hierarchy. */
  int64_t step();
  /** \brief Steps until the root reaches a goal (kGoal) or fail place (kFail), a step fires nothing
   *  (kDead: with no conditions to wait for, nothing can change any more) or `maxSteps` steps
   *  (kRunning). */
  int run(int64_t maxSteps);
  /** \brief kRunning, kGoal or kFail for the root. */
  int status() const;
  /** \brief Steps taken since construction. */
  int64_t steps() const { return steps_; }
  /** \brief Transitions fired since construction, in all instances. */
  int64_t fired() const { return fired_; }
  /** \brief The root's marking. */
  std::vector<int64_t> marking() const;
  /** \brief Number of plan instances alive (root included). */
  int instances() const;
  /** \brief Records every firing as (step, depth, program, transition) while on. */
  void setLogging(bool on) { logging_ = on; }
  /** \brief The recorded firings, flattened; clears them. */
  std::vector<int64_t> takeLog();

 private:
  struct Instance;
  Instance* acquire(int program);
  void release(Instance* inst);
  int64_t stepInstance(Instance& inst, int depth);
  void syncChild(Instance& inst, int place);
  int statusOf(const Instance& inst) const;

  std::vector<Program> programs_;
  std::vector<std::vector<int>> subplanPlaces_;  // per program, per transition: touched sub-plan places (flat)
  std::vector<std::vector<int>> subplanStart_;
  std::vector<std::unique_ptr<Instance>> storage_;
  std::vector<std::vector<Instance*>> free_;
  Instance* root_ = nullptr;
  int rootProgram_;
  int64_t steps_ = 0;
  int64_t fired_ = 0;
  bool logging_ = false;
  std::vector<int64_t> log_;
};

}  // namespace petri
}  // namespace knowbot

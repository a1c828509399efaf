// Petri net structure and token game with an incremental enabled set (the PNP engine's core).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace knowbot {
namespace petri {

/** \brief Kind of an arc: place -> transition (input), transition -> place (output), inhibitor. */
enum ArcKind : int { kInput = 0, kOutput = 1, kInhibitor = 2 };

/** \brief One arc between place `place` and transition `transition` with weight >= 1.
 *  An inhibitor arc of weight w lets the transition fire only while the place holds fewer than w tokens. */
struct Arc {
  int place = 0;
  int transition = 0;
  int64_t weight = 1;
  int kind = kInput;
};

/** \brief The immutable structure of a place/transition net, in compressed form.
 *
 *  Arcs with the same (place, transition, kind) are merged: input and output weights add up, an
 *  inhibitor keeps the smallest weight. Firing transition t removes w(p, t) and adds w(t, p) tokens;
 *  the net effect per place is kept as a list of deltas. */
class Net {
 public:
  /** \brief An enabling condition of a transition: tokens(place) >= weight, or < weight if inhibitor. */
  struct Cond {
    int place;
    int64_t weight;
    bool inhibitor;
  };
  /** \brief The change of one place's tokens when a transition fires (never 0). */
  struct Delta {
    int place;
    int64_t delta;
  };
  /** \brief A condition that depends on a place: transition and index into that transition's conditions. */
  struct Dependent {
    int transition;
    int cond;
  };

  /** \brief Builds the net. \throws std::invalid_argument on a negative size, an index out of range,
   *  a weight below 1 or an unknown kind (the message names the arc). */
  Net(int places, int transitions, const std::vector<Arc>& arcs);

  /** \brief Number of places. */
  int places() const { return places_; }
  /** \brief Number of transitions. */
  int transitions() const { return transitions_; }
  /** \brief The enabling conditions of transition t: [first, last). */
  const Cond* condsBegin(int t) const { return conds_.data() + condStart_[t]; }
  /** \brief End of the enabling conditions of transition t. */
  const Cond* condsEnd(int t) const { return conds_.data() + condStart_[t + 1]; }
  /** \brief Number of enabling conditions of transition t. */
  int condCount(int t) const { return condStart_[t + 1] - condStart_[t]; }
  /** \brief The token changes of transition t: [first, last). */
  const Delta* deltasBegin(int t) const { return deltas_.data() + deltaStart_[t]; }
  /** \brief End of the token changes of transition t. */
  const Delta* deltasEnd(int t) const { return deltas_.data() + deltaStart_[t + 1]; }
  /** \brief The conditions that read place p: [first, last). */
  const Dependent* dependentsBegin(int p) const { return deps_.data() + depStart_[p]; }
  /** \brief End of the conditions that read place p. */
  const Dependent* dependentsEnd(int p) const { return deps_.data() + depStart_[p + 1]; }
  /** \brief Input places of transition t (weight summed), sorted by place. */
  std::vector<std::pair<int, int64_t>> inputs(int t) const;
  /** \brief Output places of transition t (weight summed), sorted by place. */
  std::vector<std::pair<int, int64_t>> outputs(int t) const;
  /** \brief Whether transition t is enabled in marking m (a direct check of every condition). */
  bool enabledIn(const std::vector<int64_t>& m, int t) const;

 private:
  int places_;
  int transitions_;
  std::vector<Cond> conds_;
  std::vector<int> condStart_;
  std::vector<Delta> deltas_;
  std::vector<int> deltaStart_;
  std::vector<Dependent> deps_;
  std::vector<int> depStart_;
  std::vector<std::vector<std::pair<int, int64_t>>> in_, out_;
};

/** \brief A marking of a net with the set of enabled transitions kept up to date incrementally.
 *
 *  Each transition has a count of unmet conditions; firing t changes only the places t touches and
 *  re-examines only the conditions that read those places, so the cost of a firing does not grow with
 *  the size of the net. `enabledFullScan()` recomputes the set from scratch (for tests).
 *
 *  Step machinery (the executor's documented semantics): `beginStep()` takes a snapshot of the enabled
 *  transitions in increasing index order; `advance()` walks it, firing by itself each transition marked
 *  automatic that is still enabled when its turn comes, and returning the next non-automatic one that
 *  is still enabled (its guard is the caller's business: the caller fires it or not), or -1 at the end.
 *  Transitions enabled by firings during a step wait for the next step. */
class TokenGame {
 public:
  /** \brief A token game on `net`, with every place empty. */
  explicit TokenGame(std::shared_ptr<const Net> net);

  /** \brief The net. */
  const Net& net() const { return *net_; }
  /** \brief Sets the marking and recomputes the enabled set. \throws std::invalid_argument on a wrong
   *  size or a negative count. Cancels a step in progress. */
  void reset(const std::vector<int64_t>& marking);
  /** \brief The current marking. */
  const std::vector<int64_t>& marking() const { return m_; }
  /** \brief Tokens in place p. */
  int64_t tokens(int p) const { return m_[p]; }
  /** \brief Whether transition t is enabled (O(1)). */
  bool enabled(int t) const { return unmet_[t] == 0; }
  /** \brief Number of enabled transitions. */
  int enabledCount() const { return static_cast<int>(enabled_.size()); }
  /** \brief The enabled transitions, sorted (from the incremental set). */
  std::vector<int> enabledSorted() const;
  /** \brief The enabled transitions, sorted, recomputed from scratch (a check of the incremental set). */
  std::vector<int> enabledFullScan() const;
  /** \brief Fires t. \throws std::logic_error if t is not enabled; std::overflow_error if a count would
   *  overflow. */
  void fire(int t);
  /** \brief Fires t if it is enabled; returns whether it fired. */
  bool tryFire(int t);
  /** \brief Total transitions fired since construction. */
  int64_t firedCount() const { return fired_; }

  /** \brief Marks which transitions `advance()` fires by itself (1) and which it hands back (0).
   *  Default: none automatic. \throws std::invalid_argument on a wrong size. */
  void setAutomatic(const std::vector<char>& automatic);
  /** \brief Starts a step: snapshot of the enabled set in index order; increments `steps()`. */
  void beginStep();
  /** \brief Continues the step; see the class comment. */
  int advance();
  /** \brief Steps begun since construction. */
  int64_t steps() const { return steps_; }

  /** \brief Records every firing as (step, transition) while on. */
  void setLogging(bool on) { logging_ = on; }
  /** \brief The recorded firings, flattened (step, transition, step, transition, ...); clears them. */
  std::vector<int64_t> takeLog();

 private:
  void add(int p, int64_t delta);
  void setEnabled(int t, bool on);

  std::shared_ptr<const Net> net_;
  std::vector<int64_t> m_;
  std::vector<int> unmet_;
  std::vector<int> enabled_;  // indexed set: members
  std::vector<int> pos_;      // position in enabled_ or -1
  std::vector<char> auto_;
  std::vector<int> snapshot_;
  size_t cursor_ = 0;
  int64_t steps_ = 0;
  int64_t fired_ = 0;
  bool logging_ = false;
  std::vector<int64_t> log_;
};

}  // namespace petri
}  // namespace knowbot

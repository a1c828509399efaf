#include "petri/analysis.hpp"

#include <chrono>
#include <deque>
#include <stdexcept>
#include <unordered_map>

namespace knowbot {
namespace petri {

namespace {

struct SparseHash {
  size_t operator()(const SparseMarking& m) const {
    uint64_t h = 1469598103934665603ull;
    for (const auto& e : m) {
      h ^= static_cast<uint64_t>(e.first) * 0x9E3779B97F4A7C15ull;
      h *= 1099511628211ull;
      h ^= static_cast<uint64_t>(e.second);
      h *= 1099511628211ull;
    }
    return static_cast<size_t>(h);
  }
};

struct State {
  SparseMarking m;
  int64_t parent;     // discovery parent (-1 for the initial marking)
  int64_t omegas;     // number of omega places
  int64_t finiteSum;  // tokens in the finite places (saturating)
};

int64_t satAdd(int64_t a, int64_t b) { return a > kOmega - 1 - b ? kOmega - 1 : a + b; }

void summarise(State& s) {
  s.omegas = 0;
  s.finiteSum = 0;
  for (const auto& e : s.m) {
    if (e.second == kOmega) ++s.omegas;
    else s.finiteSum = satAdd(s.finiteSum, e.second);
  }
}

bool anyMarked(const std::vector<int64_t>& dense, const std::vector<int>& places) {
  for (int p : places)
    if (dense[p] > 0) return true;
  return false;
}

}  // namespace

ReachResult explore(const Net& net, const std::vector<int64_t>& initial, const ReachOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const int P = net.places(), T = net.transitions();
  if (static_cast<int>(initial.size()) != P) throw std::invalid_argument("initial marking size differs from the net");
  if (o.maxStates < 1) throw std::invalid_argument("maxStates must be at least 1");
  if (!(o.maxSeconds > 0)) throw std::invalid_argument("maxSeconds must be positive");
  for (int p : o.goalPlaces)
    if (p < 0 || p >= P) throw std::invalid_argument("goal place out of range");
  for (int p : o.failPlaces)
    if (p < 0 || p >= P) throw std::invalid_argument("fail place out of range");

  ReachResult r;
  r.bounds.assign(P, 0);
  std::vector<char> everEnabled(T, 0);
  std::vector<State> states;
  std::unordered_map<SparseMarking, int64_t, SparseHash> index;
  std::deque<int64_t> queue;

  auto add = [&](State s) -> std::pair<int64_t, bool> {
    auto it = index.find(s.m);
    if (it != index.end()) return {it->second, false};
    const int64_t id = static_cast<int64_t>(states.size());
    for (const auto& e : s.m)
      if (e.second > r.bounds[e.first]) r.bounds[e.first] = e.second;
    index.emplace(s.m, id);
    states.push_back(std::move(s));
    queue.push_back(id);
    return {id, true};
  };

  State s0;
  for (int p = 0; p < P; ++p) {
    if (initial[p] < 0) throw std::invalid_argument("negative initial marking");
    if (initial[p] > 0) s0.m.push_back({p, initial[p]});
  }
  s0.parent = -1;
  summarise(s0);
  add(std::move(s0));

  std::vector<int64_t> cur(P, 0), next(P, 0), anc(P, 0);
  bool limit = false;
  int64_t expanded = 0;
  while (!queue.empty() && !limit) {
    const int64_t sid = queue.front();
    queue.pop_front();
    if ((++expanded & 255) == 0) {
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      if (el > o.maxSeconds) {
        r.stopped = "time";
        limit = true;
        queue.push_front(sid);
        break;
      }
    }
    std::fill(cur.begin(), cur.end(), 0);
    for (const auto& e : states[sid].m) cur[e.first] = e.second;
    const bool isGoal = anyMarked(cur, o.goalPlaces), isFail = anyMarked(cur, o.failPlaces);
    if (isGoal) ++r.goalStates;
    if (isFail) ++r.failStates;
    bool any = false;
    for (int t = 0; t < T; ++t) {
      if (!net.enabledIn(cur, t)) continue;
      any = true;
      everEnabled[t] = 1;
      next = cur;
      for (const Net::Delta* d = net.deltasBegin(t); d != net.deltasEnd(t); ++d) {
        int64_t& v = next[d->place];
        if (v == kOmega) continue;
        v = d->delta > 0 ? satAdd(v, d->delta) : v + d->delta;
      }
      State ns;
      for (int p = 0; p < P; ++p)
        if (next[p] != 0) ns.m.push_back({p, next[p]});
      ns.parent = sid;
      summarise(ns);
      if (o.coverability) {
        bool changed = true;
        while (changed) {  // accelerate against every ancestor until nothing more becomes omega
          changed = false;
          for (int64_t a = sid; a >= 0; a = states[a].parent) {
            const State& as = states[a];
            if (ns.omegas < as.omegas) continue;
            if (ns.omegas == as.omegas && ns.finiteSum <= as.finiteSum) continue;
            std::fill(anc.begin(), anc.end(), 0);
            for (const auto& e : as.m) anc[e.first] = e.second;
            bool covers = true, strict = false;
            for (int p = 0; p < P && covers; ++p) {
              if (next[p] < anc[p]) covers = false;
              else if (next[p] > anc[p]) strict = true;
            }
            if (!covers || !strict) continue;
            for (int p = 0; p < P; ++p)
              if (next[p] > anc[p] && next[p] != kOmega) {
                next[p] = kOmega;
                changed = true;
              }
            if (changed) {
              r.omega = true;
              ns.m.clear();
              for (int p = 0; p < P; ++p)
                if (next[p] != 0) ns.m.push_back({p, next[p]});
              summarise(ns);
              break;
            }
          }
        }
      }
      ++r.edges;
      if (static_cast<int64_t>(states.size()) >= o.maxStates && index.find(ns.m) == index.end()) {
        r.stopped = "states";
        limit = true;
        break;
      }
      const auto res = add(std::move(ns));
      if (o.keepGraph) r.graph.push_back({sid, t, res.first});
    }
    if (!any && !limit && !isGoal && !isFail) {
      ++r.deadlockCount;
      if (static_cast<int>(r.deadlocks.size()) < o.maxDeadlocks) r.deadlocks.push_back(states[sid].m);
    }
  }
  r.states = static_cast<int64_t>(states.size());
  r.complete = !limit && queue.empty();
  for (int t = 0; t < T; ++t)
    if (!everEnabled[t]) r.deadTransitions.push_back(t);
  if (o.keepGraph) {
    r.markings.reserve(states.size());
    for (const State& s : states) {
      std::vector<int64_t> d(P, 0);
      for (const auto& e : s.m) d[e.first] = e.second;
      r.markings.push_back(std::move(d));
    }
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace petri
}  // namespace knowbot

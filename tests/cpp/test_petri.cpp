// Unit tests of cpp/petri on small nets whose firings, enabled sets and reachability graphs are known.
#include <cstdio>
#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "petri/analysis.hpp"
#include "petri/machine.hpp"
#include "petri/net.hpp"

using namespace knowbot::petri;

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

template <typename F>
bool throws(F f) {
  try {
    f();
  } catch (const std::exception&) {
    return true;
  }
  return false;
}

using V = std::vector<int64_t>;
using I = std::vector<int>;

/** A chain p0 -t0-> p1 -t1-> ... -t(n-1)-> pn. */
std::shared_ptr<Net> chain(int n) {
  std::vector<Arc> a;
  for (int t = 0; t < n; ++t) {
    a.push_back({t, t, 1, kInput});
    a.push_back({t + 1, t, 1, kOutput});
  }
  return std::make_shared<Net>(n + 1, n, a);
}

void testFiringRule() {
  // t0 takes 2 from p0 and puts 3 in p1; t1 takes 1 from p1, inhibited while p2 holds 1 or more.
  auto net = std::make_shared<Net>(3, 2, std::vector<Arc>{{0, 0, 2, kInput}, {1, 0, 3, kOutput},
                                                          {1, 1, 1, kInput}, {2, 1, 1, kInhibitor}});
  TokenGame g(net);
  g.reset({3, 0, 0});
  CHECK(g.enabled(0));
  CHECK(!g.enabled(1));
  g.fire(0);
  CHECK(g.marking() == V({1, 3, 0}));
  CHECK(!g.enabled(0));  // one token left, weight 2
  CHECK(g.enabled(1));
  CHECK(throws([&] { g.fire(0); }));
  g.fire(1);
  CHECK(g.marking() == V({1, 2, 0}));
  g.reset({0, 2, 1});  // the inhibitor place is marked
  CHECK(!g.enabled(1));
  CHECK(g.enabledSorted().empty());
  CHECK(!g.tryFire(1));
  CHECK(g.enabledFullScan().empty());
  // Merged duplicate arcs: two input arcs of weight 1 from the same place need 2 tokens.
  auto dup = std::make_shared<Net>(2, 1, std::vector<Arc>{{0, 0, 1, kInput}, {0, 0, 1, kInput}, {1, 0, 1, kOutput}});
  TokenGame d(dup);
  d.reset({1, 0});
  CHECK(!d.enabled(0));
  d.reset({2, 0});
  CHECK(d.enabled(0));
  d.fire(0);
  CHECK(d.marking() == V({0, 1}));
  // A self-loop (read arc): p0 is input and output; only p1 changes.
  auto loop = std::make_shared<Net>(2, 1, std::vector<Arc>{{0, 0, 1, kInput}, {0, 0, 1, kOutput}, {1, 0, 1, kOutput}});
  TokenGame l(loop);
  l.reset({1, 0});
  l.fire(0);
  l.fire(0);
  CHECK(l.marking() == V({1, 2}));
  CHECK(l.firedCount() == 2);
}

void testBadNets() {
  CHECK(throws([] { Net(1, 1, {{1, 0, 1, kInput}}); }));
  CHECK(throws([] { Net(1, 1, {{0, 1, 1, kInput}}); }));
  CHECK(throws([] { Net(1, 1, {{0, 0, 0, kInput}}); }));
  CHECK(throws([] { Net(1, 1, {{0, 0, 1, 7}}); }));
  CHECK(throws([] { Net(-1, 0, {}); }));
  auto net = chain(2);
  TokenGame g(net);
  CHECK(throws([&] { g.reset({1, 0}); }));
  CHECK(throws([&] { g.reset({-1, 0, 0}); }));
  CHECK(throws([&] { g.fire(5); }));
  CHECK(throws([&] { g.setAutomatic({1}); }));
  // Overflow is reported, not wrapped.
  auto src = std::make_shared<Net>(1, 1, std::vector<Arc>{{0, 0, INT64_MAX, kOutput}});
  TokenGame s(src);
  s.reset({1});
  CHECK(throws([&] { s.fire(0); }));
}

/** Incremental enabled set == full scan on random nets and random firing sequences. */
void testIncrementalEqualsFullScan() {
  uint64_t seed = 12345;
  auto rnd = [&](int n) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((seed >> 33) % static_cast<uint64_t>(n));
  };
  for (int trial = 0; trial < 200; ++trial) {
    const int P = 1 + rnd(8), T = 1 + rnd(8);
    std::vector<Arc> arcs;
    const int A = rnd(20);
    for (int i = 0; i < A; ++i) arcs.push_back({rnd(P), rnd(T), 1 + rnd(3), rnd(3)});
    auto net = std::make_shared<Net>(P, T, arcs);
    TokenGame g(net);
    V m(P);
    for (auto& x : m) x = rnd(4);
    g.reset(m);
    for (int k = 0; k < 50; ++k) {
      CHECK(g.enabledSorted() == g.enabledFullScan());
      const auto en = g.enabledSorted();
      if (en.empty()) break;
      g.fire(en[rnd(static_cast<int>(en.size()))]);
    }
  }
}

void testStepSemantics() {
  // p0 feeds t0 and t1 (conflict); t0 -> p1 -> t2 -> p2.
  auto net = std::make_shared<Net>(4, 3, std::vector<Arc>{{0, 0, 1, kInput}, {1, 0, 1, kOutput}, {0, 1, 1, kInput},
                                                          {3, 1, 1, kOutput}, {1, 2, 1, kInput}, {2, 2, 1, kOutput}});
  TokenGame g(net);
  g.reset({1, 0, 0, 0});
  g.setAutomatic({1, 1, 1});
  g.setLogging(true);
  g.beginStep();
  CHECK(g.advance() == -1);
  CHECK(g.marking() == V({0, 1, 0, 0}));  // t0 (lower index) wins the conflict; t2 waits for the next step
  g.beginStep();
  CHECK(g.advance() == -1);
  CHECK(g.marking() == V({0, 0, 1, 0}));
  CHECK(g.takeLog() == V({1, 0, 2, 2}));
  CHECK(g.steps() == 2);
  // A non-automatic transition is handed back; skipping it lets the next one fire.
  g.reset({1, 0, 0, 0});
  g.setAutomatic({0, 1, 1});
  g.beginStep();
  CHECK(g.advance() == 0);
  CHECK(g.advance() == -1);  // t1 fired by itself
  CHECK(g.marking() == V({0, 0, 0, 1}));
}

Program programOf(const std::string& name, std::shared_ptr<Net> net, V initial) {
  Program p;
  p.name = name;
  p.initial = std::move(initial);
  p.child.assign(net->places(), -1);
  p.guard.assign(net->transitions(), kGuardTrue);
  p.guardPlace.assign(net->transitions(), -1);
  p.net = std::move(net);
  return p;
}

void testMachine() {
  // Linear: 4 transitions to the goal, one per step.
  Program lin = programOf("lin", chain(4), {1, 0, 0, 0, 0});
  lin.goalPlaces = {4};
  lin.goalTokens = {1};
  {
    Machine m({lin}, 0);
    CHECK(m.run(100) == kGoal);
    CHECK(m.steps() == 4);
    CHECK(m.fired() == 4);
    m.reset();
    CHECK(m.status() == kRunning);
    CHECK(m.run(2) == kRunning);
    CHECK(m.marking() == V({0, 0, 1, 0, 0}));
  }
  // Parent: p0 -start-> p1 (runs "lin") -end [lin.finished]-> p2 (goal).
  Program parent = programOf("parent", chain(2), {1, 0, 0});
  parent.child[1] = 1;
  parent.guard[1] = kGuardChildFinished;
  parent.guardPlace[1] = 1;
  parent.goalPlaces = {2};
  parent.goalTokens = {1};
  {
    Machine m({parent, lin}, 0);
    CHECK(m.run(100) == kGoal);
    // step 1: start; steps 2-5: the child's 4 firings (goal at step 5); step 5 also fires the end.
    CHECK(m.steps() == 5);
    CHECK(m.fired() == 6);
    CHECK(m.instances() == 1);  // the child was dropped when its place emptied
  }
  // A fail place is reached: the end's guard `finished` never holds, `failed` does.
  Program bad = lin;
  bad.goalPlaces.clear();
  bad.goalTokens.clear();
  bad.failPlaces = {4};
  bad.failTokens = {1};
  {
    Program par = parent;
    Machine m({par, bad}, 0);
    CHECK(m.run(100) == kDead);  // the child failed, nothing fires any more
    CHECK(m.instances() == 2);
  }
  // Cycles of sub-plans are refused.
  Program a = programOf("a", chain(1), {1, 0});
  Program b = programOf("b", chain(1), {1, 0});
  a.child[1] = 1;
  b.child[1] = 0;
  CHECK(throws([&] { Machine({a, b}, 0); }));
  Program c = a;
  c.guard[0] = kGuardChildFinished;  // reads a place that runs no sub-plan
  c.guardPlace[0] = 0;
  c.child[1] = -1;
  CHECK(throws([&] { Machine({c}, 0); }));
}

void testExplore() {
  // Fork/join: p0 -f-> p1, p2; p1 -a-> p3; p2 -b-> p4; p3, p4 -j-> p5.
  std::vector<Arc> arcs = {{0, 0, 1, kInput}, {1, 0, 1, kOutput}, {2, 0, 1, kOutput}, {1, 1, 1, kInput},
                           {3, 1, 1, kOutput}, {2, 2, 1, kInput}, {4, 2, 1, kOutput}, {3, 3, 1, kInput},
                           {4, 3, 1, kInput}, {5, 3, 1, kOutput}};
  Net fj(6, 4, arcs);
  ReachOptions o;
  o.keepGraph = true;
  o.goalPlaces = {5};
  ReachResult r = explore(fj, {1, 0, 0, 0, 0, 0}, o);
  // States: {p0}, {p1,p2}, {p3,p2}, {p1,p4}, {p3,p4}, {p5}; edges: f, a, b, b, a, j.
  CHECK(r.states == 6);
  CHECK(r.edges == 6);
  CHECK(r.complete);
  CHECK(!r.omega);
  CHECK(r.deadlockCount == 0);
  CHECK(r.goalStates == 1);
  CHECK(r.deadTransitions.empty());
  CHECK(r.bounds == V({1, 1, 1, 1, 1, 1}));
  std::set<V> ms(r.markings.begin(), r.markings.end());
  CHECK(ms.count(V({0, 0, 1, 1, 0, 0})) == 1);
  CHECK(r.graph.size() == 6);
  // A deadlock: two transitions compete for one token, one path ends in a dead non-goal place.
  Net d(3, 2, {{0, 0, 1, kInput}, {1, 0, 1, kOutput}, {0, 1, 1, kInput}, {2, 1, 1, kOutput}});
  ReachOptions od;
  od.goalPlaces = {1};
  ReachResult rd = explore(d, {1, 0, 0}, od);
  CHECK(rd.states == 3);
  CHECK(rd.deadlockCount == 1);
  CHECK(rd.deadlocks.size() == 1 && rd.deadlocks[0] == SparseMarking({{2, 1}}));
  // A dead transition: needs 2 tokens, never has them.
  Net dt(2, 1, {{0, 0, 2, kInput}, {1, 0, 1, kOutput}});
  CHECK(explore(dt, {1, 0}, ReachOptions()).deadTransitions == I({0}));
  // Unbounded: t0 puts a token back in p0 and one in p1 each time.
  Net u(2, 1, {{0, 0, 1, kInput}, {0, 0, 1, kOutput}, {1, 0, 1, kOutput}});
  ReachResult ru = explore(u, {1, 0}, ReachOptions());
  CHECK(ru.omega);
  CHECK(ru.complete);
  CHECK(ru.bounds[1] == kOmega);
  CHECK(ru.states == 2);
  ReachOptions lim;
  lim.coverability = false;
  lim.maxStates = 50;
  ReachResult rl = explore(u, {1, 0}, lim);
  CHECK(!rl.complete);
  CHECK(rl.stopped == "states");
  CHECK(rl.states == 50);
  CHECK(throws([&] { explore(u, {1}, ReachOptions()); }));
}

int main() {
  testFiringRule();
  testBadNets();
  testIncrementalEqualsFullScan();
  testStepSemantics();
  testMachine();
  testExplore();
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}

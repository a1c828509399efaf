#include "petri/machine.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>

namespace knowbot {
namespace petri {

struct Machine::Instance {
  int program;
  TokenGame game;
  std::vector<std::pair<int, Instance*>> children;  // sorted by place
  int status = kRunning;
  Instance(int prog, std::shared_ptr<const Net> net) : program(prog), game(std::move(net)) {}
};

Machine::Machine(std::vector<Program> programs, int root) : programs_(std::move(programs)), rootProgram_(root) {
  const int n = static_cast<int>(programs_.size());
  if (root < 0 || root >= n) throw std::invalid_argument("root program out of range");
  for (int i = 0; i < n; ++i) {
    const Program& pr = programs_[i];
    const std::string who = "program " + std::to_string(i) + " (" + pr.name + ")";
    if (!pr.net) throw std::invalid_argument(who + ": no net");
    const int P = pr.net->places(), T = pr.net->transitions();
    if (static_cast<int>(pr.initial.size()) != P) throw std::invalid_argument(who + ": initial marking size");
    if (static_cast<int>(pr.child.size()) != P) throw std::invalid_argument(who + ": child size");
    if (static_cast<int>(pr.guard.size()) != T || static_cast<int>(pr.guardPlace.size()) != T)
      throw std::invalid_argument(who + ": guard size");
    if (pr.goalPlaces.size() != pr.goalTokens.size() || pr.failPlaces.size() != pr.failTokens.size())
      throw std::invalid_argument(who + ": goal/fail sizes");
    for (int c : pr.child)
      if (c < -1 || c >= n) throw std::invalid_argument(who + ": child program out of range");
    for (int t = 0; t < T; ++t) {
      const int g = pr.guard[t];
      if (g < kGuardTrue || g > kGuardChildFailed) throw std::invalid_argument(who + ": unknown guard kind");
      if (g >= kGuardChildFinished) {
        const int p = pr.guardPlace[t];
        if (p < 0 || p >= P || pr.child[p] < 0)
          throw std::invalid_argument(who + ": guard of transition " + std::to_string(t) + " reads no sub-plan place");
      }
    }
    for (int p : pr.goalPlaces)
      if (p < 0 || p >= P) throw std::invalid_argument(who + ": goal place out of range");
    for (int p : pr.failPlaces)
      if (p < 0 || p >= P) throw std::invalid_argument(who + ": fail place out of range");
  }
  // Cycles of sub-plans would create instances without end.
  std::vector<int> colour(n, 0);
  std::function<void(int)> visit = [&](int i) {
    colour[i] = 1;
    for (int c : programs_[i].child) {
      if (c < 0) continue;
      if (colour[c] == 1)
        throw std::invalid_argument("cycle of sub-plans through " + programs_[c].name);
      if (colour[c] == 0) visit(c);
    }
    colour[i] = 2;
  };
  visit(root);
  subplanPlaces_.resize(n);
  subplanStart_.resize(n);
  free_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Program& pr = programs_[i];
    const int T = pr.net->transitions();
    subplanStart_[i].assign(T + 1, 0);
    for (int t = 0; t < T; ++t) {
      for (const Net::Delta* d = pr.net->deltasBegin(t); d != pr.net->deltasEnd(t); ++d)
        if (pr.child[d->place] >= 0) subplanPlaces_[i].push_back(d->place);
      subplanStart_[i][t + 1] = static_cast<int>(subplanPlaces_[i].size());
    }
  }
  reset();
}

Machine::~Machine() = default;

Machine::Instance* Machine::acquire(int program) {
  Instance* inst;
  if (!free_[program].empty()) {
    inst = free_[program].back();
    free_[program].pop_back();
  } else {
    storage_.push_back(std::make_unique<Instance>(program, programs_[program].net));
    inst = storage_.back().get();
  }
  inst->game.reset(programs_[program].initial);
  inst->children.clear();
  for (int p = 0; p < static_cast<int>(programs_[program].child.size()); ++p)
    if (programs_[program].child[p] >= 0 && inst->game.tokens(p) > 0) syncChild(*inst, p);
  inst->status = statusOf(*inst);
  return inst;
}

void Machine::release(Instance* inst) {
  for (auto& c : inst->children) release(c.second);
  inst->children.clear();
  free_[inst->program].push_back(inst);
}

void Machine::reset() {
  if (root_) release(root_);
  root_ = acquire(rootProgram_);
}

int Machine::statusOf(const Instance& inst) const {
  const Program& pr = programs_[inst.program];
  for (size_t i = 0; i < pr.failPlaces.size(); ++i)
    if (inst.game.tokens(pr.failPlaces[i]) >= pr.failTokens[i]) return kFail;
  for (size_t i = 0; i < pr.goalPlaces.size(); ++i)
    if (inst.game.tokens(pr.goalPlaces[i]) >= pr.goalTokens[i]) return kGoal;
  return kRunning;
}

void Machine::syncChild(Instance& inst, int place) {
  auto it = std::lower_bound(inst.children.begin(), inst.children.end(), place,
                             [](const std::pair<int, Instance*>& a, int p) { return a.first < p; });
  const bool has = it != inst.children.end() && it->first == place;
  const bool marked = inst.game.tokens(place) > 0;
  if (marked && !has) {
    Instance* c = acquire(programs_[inst.program].child[place]);
    inst.children.insert(it, {place, c});
  } else if (!marked && has) {
    Instance* c = it->second;
    inst.children.erase(it);
    release(c);
  }
}

int64_t Machine::stepInstance(Instance& inst, int depth) {
  int64_t n = 0;
  for (auto& c : inst.children) {
    Instance& ch = *c.second;
    if (ch.status != kRunning) continue;
    n += stepInstance(ch, depth + 1);
    ch.status = statusOf(ch);
  }
  const Program& pr = programs_[inst.program];
  const int* sp = subplanPlaces_[inst.program].data();
  const int* ss = subplanStart_[inst.program].data();
  TokenGame& g = inst.game;
  g.beginStep();
  for (int t = g.advance(); t >= 0; t = g.advance()) {
    bool ok;
    switch (pr.guard[t]) {
      case kGuardTrue: ok = true; break;
      case kGuardFalse: ok = false; break;
      default: {
        const int p = pr.guardPlace[t];
        ok = false;
        for (const auto& c : inst.children)
          if (c.first == p) {
            ok = c.second->status == (pr.guard[t] == kGuardChildFinished ? kGoal : kFail);
            break;
          }
      }
    }
    if (!ok) continue;
    g.fire(t);
    ++n;
    if (logging_) {
      log_.push_back(steps_);
      log_.push_back(depth);
      log_.push_back(inst.program);
      log_.push_back(t);
    }
    for (int k = ss[t]; k < ss[t + 1]; ++k) syncChild(inst, sp[k]);
  }
  return n;
}

int64_t Machine::step() {
  ++steps_;
  const int64_t n = stepInstance(*root_, 0);
  root_->status = statusOf(*root_);
  fired_ += n;
  return n;
}

int Machine::run(int64_t maxSteps) {
  for (int64_t i = 0; i < maxSteps; ++i) {
    if (root_->status != kRunning) return root_->status;
    if (step() == 0) return root_->status != kRunning ? root_->status : kDead;
  }
  return root_->status;
}

int Machine::status() const { return root_->status; }

std::vector<int64_t> Machine::marking() const { return root_->game.marking(); }

int Machine::instances() const {
  std::function<int(const Instance&)> count = [&](const Instance& i) {
    int n = 1;
    for (const auto& c : i.children) n += count(*c.second);
    return n;
  };
  return count(*root_);
}

std::vector<int64_t> Machine::takeLog() {
  std::vector<int64_t> r;
  r.swap(log_);
  return r;
}

}  // namespace petri
}  // namespace knowbot

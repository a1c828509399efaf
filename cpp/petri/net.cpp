#include "petri/net.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

namespace knowbot {
namespace petri {

namespace {
std::string arcName(size_t i, const Arc& a) {
  return "arc " + std::to_string(i) + " (place " + std::to_string(a.place) + ", transition " +
         std::to_string(a.transition) + ")";
}
}  // namespace

Net::Net(int places, int transitions, const std::vector<Arc>& arcs) : places_(places), transitions_(transitions) {
  if (places < 0 || transitions < 0) throw std::invalid_argument("negative number of places or transitions");
  // (transition, place, kind) -> weight, merged
  std::map<std::tuple<int, int, int>, int64_t> merged;
  for (size_t i = 0; i < arcs.size(); ++i) {
    const Arc& a = arcs[i];
    if (a.place < 0 || a.place >= places) throw std::invalid_argument(arcName(i, a) + ": place out of range");
    if (a.transition < 0 || a.transition >= transitions)
      throw std::invalid_argument(arcName(i, a) + ": transition out of range");
    if (a.weight < 1) throw std::invalid_argument(arcName(i, a) + ": weight must be at least 1");
    if (a.kind != kInput && a.kind != kOutput && a.kind != kInhibitor)
      throw std::invalid_argument(arcName(i, a) + ": unknown arc kind " + std::to_string(a.kind));
    auto key = std::make_tuple(a.transition, a.place, a.kind);
    auto it = merged.find(key);
    if (it == merged.end()) {
      merged.emplace(key, a.weight);
    } else if (a.kind == kInhibitor) {
      it->second = std::min(it->second, a.weight);
    } else {
      if (it->second > std::numeric_limits<int64_t>::max() - a.weight)
        throw std::invalid_argument(arcName(i, a) + ": weight overflow");
      it->second += a.weight;
    }
  }
  in_.assign(transitions, {});
  out_.assign(transitions, {});
  std::vector<std::vector<Cond>> conds(transitions);
  std::vector<std::map<int, int64_t>> delta(transitions);
  for (const auto& kv : merged) {
    const int t = std::get<0>(kv.first), p = std::get<1>(kv.first), k = std::get<2>(kv.first);
    const int64_t w = kv.second;
    if (k == kInput) {
      conds[t].push_back({p, w, false});
      in_[t].push_back({p, w});
      delta[t][p] -= w;
    } else if (k == kOutput) {
      out_[t].push_back({p, w});
      delta[t][p] += w;
    } else {
      conds[t].push_back({p, w, true});
    }
  }
  condStart_.assign(transitions + 1, 0);
  deltaStart_.assign(transitions + 1, 0);
  std::vector<int> depCount(places, 0);
  for (int t = 0; t < transitions; ++t) {
    condStart_[t + 1] = condStart_[t] + static_cast<int>(conds[t].size());
    for (const Cond& c : conds[t]) {
      conds_.push_back(c);
      ++depCount[c.place];
    }
    for (const auto& d : delta[t])
      if (d.second != 0) deltas_.push_back({d.first, d.second});
    deltaStart_[t + 1] = static_cast<int>(deltas_.size());
  }
  depStart_.assign(places + 1, 0);
  for (int p = 0; p < places; ++p) depStart_[p + 1] = depStart_[p] + depCount[p];
  deps_.assign(depStart_[places], {0, 0});
  std::vector<int> fill(depStart_.begin(), depStart_.end() - 1);
  for (int t = 0; t < transitions; ++t)
    for (int c = condStart_[t]; c < condStart_[t + 1]; ++c) deps_[fill[conds_[c].place]++] = {t, c - condStart_[t]};
}

std::vector<std::pair<int, int64_t>> Net::inputs(int t) const { return in_.at(t); }
std::vector<std::pair<int, int64_t>> Net::outputs(int t) const { return out_.at(t); }

bool Net::enabledIn(const std::vector<int64_t>& m, int t) const {
  for (const Cond* c = condsBegin(t); c != condsEnd(t); ++c) {
    const bool ok = c->inhibitor ? m[c->place] < c->weight : m[c->place] >= c->weight;
    if (!ok) return false;
  }
  return true;
}

// ---- TokenGame ----------------------------------------------------------------------------------

TokenGame::TokenGame(std::shared_ptr<const Net> net) : net_(std::move(net)) {
  if (!net_) throw std::invalid_argument("null net");
  m_.assign(net_->places(), 0);
  unmet_.assign(net_->transitions(), 0);
  pos_.assign(net_->transitions(), -1);
  auto_.assign(net_->transitions(), 0);
  reset(m_);
}

void TokenGame::reset(const std::vector<int64_t>& marking) {
  if (static_cast<int>(marking.size()) != net_->places())
    throw std::invalid_argument("marking has " + std::to_string(marking.size()) + " places, the net " +
                                std::to_string(net_->places()));
  for (size_t p = 0; p < marking.size(); ++p)
    if (marking[p] < 0) throw std::invalid_argument("negative token count in place " + std::to_string(p));
  m_ = marking;
  enabled_.clear();
  std::fill(pos_.begin(), pos_.end(), -1);
  for (int t = 0; t < net_->transitions(); ++t) {
    int unmet = 0;
    for (const Net::Cond* c = net_->condsBegin(t); c != net_->condsEnd(t); ++c) {
      const bool ok = c->inhibitor ? m_[c->place] < c->weight : m_[c->place] >= c->weight;
      unmet += ok ? 0 : 1;
    }
    unmet_[t] = unmet;
    if (unmet == 0) setEnabled(t, true);
  }
  snapshot_.clear();
  cursor_ = 0;
}

void TokenGame::setEnabled(int t, bool on) {
  if (on) {
    if (pos_[t] >= 0) return;
    pos_[t] = static_cast<int>(enabled_.size());
    enabled_.push_back(t);
  } else {
    const int i = pos_[t];
    if (i < 0) return;
    const int last = enabled_.back();
    enabled_[i] = last;
    pos_[last] = i;
    enabled_.pop_back();
    pos_[t] = -1;
  }
}

void TokenGame::add(int p, int64_t delta) {
  const int64_t before = m_[p];
  if (delta > 0 && before > std::numeric_limits<int64_t>::max() - delta)
    throw std::overflow_error("token count overflow in place " + std::to_string(p));
  const int64_t after = before + delta;
  m_[p] = after;
  for (const Net::Dependent* d = net_->dependentsBegin(p); d != net_->dependentsEnd(p); ++d) {
    const Net::Cond& c = net_->condsBegin(d->transition)[d->cond];
    const bool was = c.inhibitor ? before < c.weight : before >= c.weight;
    const bool now = c.inhibitor ? after < c.weight : after >= c.weight;
    if (was == now) continue;
    int& u = unmet_[d->transition];
    if (now) {
      if (--u == 0) setEnabled(d->transition, true);
    } else {
      if (u++ == 0) setEnabled(d->transition, false);
    }
  }
}

void TokenGame::fire(int t) {
  if (t < 0 || t >= net_->transitions()) throw std::out_of_range("transition " + std::to_string(t) + " out of range");
  if (unmet_[t] != 0) throw std::logic_error("transition " + std::to_string(t) + " is not enabled");
  for (const Net::Delta* d = net_->deltasBegin(t); d != net_->deltasEnd(t); ++d) add(d->place, d->delta);
  ++fired_;
  if (logging_) {
    log_.push_back(steps_);
    log_.push_back(t);
  }
}

bool TokenGame::tryFire(int t) {
  if (t < 0 || t >= net_->transitions() || unmet_[t] != 0) return false;
  fire(t);
  return true;
}

std::vector<int> TokenGame::enabledSorted() const {
  std::vector<int> r(enabled_);
  std::sort(r.begin(), r.end());
  return r;
}

std::vector<int> TokenGame::enabledFullScan() const {
  std::vector<int> r;
  for (int t = 0; t < net_->transitions(); ++t)
    if (net_->enabledIn(m_, t)) r.push_back(t);
  return r;
}

void TokenGame::setAutomatic(const std::vector<char>& automatic) {
  if (static_cast<int>(automatic.size()) != net_->transitions())
    throw std::invalid_argument("automatic flags for " + std::to_string(automatic.size()) + " transitions, the net has " +
                                std::to_string(net_->transitions()));
  auto_ = automatic;
}

void TokenGame::beginStep() {
  snapshot_.assign(enabled_.begin(), enabled_.end());
  std::sort(snapshot_.begin(), snapshot_.end());
  cursor_ = 0;
  ++steps_;
}

int TokenGame::advance() {
  while (cursor_ < snapshot_.size()) {
    const int t = snapshot_[cursor_++];
    if (unmet_[t] != 0) continue;
    if (!auto_[t]) return t;
    fire(t);
  }
  return -1;
}

std::vector<int64_t> TokenGame::takeLog() {
  std::vector<int64_t> r;
  r.swap(log_);
  return r;
}

}  // namespace petri
}  // namespace knowbot

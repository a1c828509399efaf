// pocketsphinx's allphone search (CI phones, no phone LM) on senone scores computed by the grammar pass.
// Every step mirrors allphone_search.c and hmm.c (hmm_vit_eval_3st_lr) of pocketsphinx 5, so the
// path, its segments and their scores are those of pocketsphinx's phone loop: the order in which
// history entries are made and compared, the strict comparisons that break ties, the beams, and the
// quirks (the first history entry is the root; a missing skip transition leaves the previous candidate).
#include "speech/phone_loop.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>

namespace knowbot {
namespace speech {

namespace {

constexpr int kShift = 10;                               // SENSCR_SHIFT
constexpr int kWorst = static_cast<int>(0xE0000000);     // WORST_SCORE
constexpr int kTmatWorst = -255;                         // TMAT_WORST_SCORE

/** logmath_log with shift 0: (int)(log(p) / log(base)), the zero value for p <= 0. */
int logmathLog(double p, double logBase) {
  if (p <= 0) return INT32_MIN >> 2;
  return static_cast<int>(std::log(p) * (1.0 / std::log(logBase)));
}

struct Hmm {
  int in = kWorst, s1 = kWorst, s2 = kWorst, out = kWorst;
  int inHist = -1, h1 = -1, h2 = -1, outHist = -1;
  int best = kWorst;
  int frame = -1;
  void clear() { *this = Hmm(); }
};

struct History {
  int ef;
  int phone;
  int hist;
  int score;
  int tscore;
};

/** hmm_vit_eval_3st_lr: one frame of a three-state left-to-right HMM. */
int vitEval(Hmm& h, const uint8_t* tp, int e0, int e1, int e2) {
  auto tprob = [tp](int i, int j) { return -static_cast<int>(tp[i * 4 + j]); };
  int s2 = h.s2 + e2;
  int s1 = h.s1 + e1;
  int s0 = h.in + e0;
  int best = kWorst;
  int t2 = INT_MIN;
  int t0, t1;
  if (s1 > kWorst) {
    t1 = s2 + tprob(2, 3);
    if (tprob(1, 3) > kTmatWorst) t2 = s1 + tprob(1, 3);
    int s3;
    if (t1 > t2) {
      s3 = t1;
      h.outHist = h.h2;
    } else {
      s3 = t2;
      h.outHist = h.h1;
    }
    if (s3 < kWorst) s3 = kWorst;
    h.out = s3;
    best = s3;
  }
  t0 = s2 + tprob(2, 2);
  t1 = s1 + tprob(1, 2);
  if (tprob(0, 2) > kTmatWorst) t2 = s0 + tprob(0, 2);
  if (t0 > t1) {
    if (t2 > t0) {
      s2 = t2;
      h.h2 = h.inHist;
    } else {
      s2 = t0;
    }
  } else {
    if (t2 > t1) {
      s2 = t2;
      h.h2 = h.inHist;
    } else {
      s2 = t1;
      h.h2 = h.h1;
    }
  }
  if (s2 < kWorst) s2 = kWorst;
  if (s2 > best) best = s2;
  h.s2 = s2;
  t0 = s1 + tprob(1, 1);
  t1 = s0 + tprob(0, 1);
  if (t0 > t1) {
    s1 = t0;
  } else {
    s1 = t1;
    h.h1 = h.inHist;
  }
  if (s1 < kWorst) s1 = kWorst;
  if (s1 > best) best = s1;
  h.s1 = s1;
  s0 = s0 + tprob(0, 0);
  if (s0 < kWorst) s0 = kWorst;
  if (s0 > best) best = s0;
  h.in = s0;
  h.best = best;
  return best;
}

}  // namespace

PhoneLoop::PhoneLoop(const std::vector<std::array<int, 3>>& senones,
                     const std::vector<std::array<float, 12>>& transitions, int silence, int nSenones,
                     const PhoneLoopSettings& s)
    : senones_(senones), silence_(silence), nSenones_(nSenones) {
  if (senones.empty()) throw PhoneLoopError("the phone loop needs at least one phone");
  if (transitions.size() != senones.size())
    throw PhoneLoopError("one transition matrix per phone: " + std::to_string(senones.size()) + " phones, " +
                         std::to_string(transitions.size()) + " matrices");
  if (nSenones <= 0 || nSenones > 32767) throw PhoneLoopError("the senone count must be 1..32767");
  if (silence < 0 || silence >= static_cast<int>(senones.size()))
    throw PhoneLoopError("the silence phone " + std::to_string(silence) + " is not one of the phones");
  for (size_t p = 0; p < senones.size(); ++p)
    for (int id : senones[p])
      if (id < 0 || id >= nSenones)
        throw PhoneLoopError("phone " + std::to_string(p) + " has senone " + std::to_string(id) +
                             ", outside 0.." + std::to_string(nSenones - 1));
  for (double v : {s.beam, s.phoneBeam, s.insertion})
    if (!(v > 0 && v <= 1)) throw PhoneLoopError("beams and the insertion probability must be in (0, 1]");
  if (!(s.logBase > 1)) throw PhoneLoopError("the log base must be above 1");
  // tmat_init: normalise each row, floor its non-zero entries, normalise again (in float32), then
  // -logmath_log(p) >> SENSCR_SHIFT, capped at 255
  tp_.resize(transitions.size());
  for (size_t p = 0; p < transitions.size(); ++p) {
    for (int j = 0; j < 3; ++j) {
      float row[4];
      for (int k = 0; k < 4; ++k) {
        row[k] = transitions[p][j * 4 + k];
        if (!(row[k] >= 0) || !std::isfinite(row[k]))
          throw PhoneLoopError("phone " + std::to_string(p) + "'s transition matrix has a value that is not "
                               "a probability");
      }
      auto norm = [&row]() {
        double sum = 0;
        for (float v : row) sum += v;
        if (sum != 0) {
          double f = 1.0 / sum;
          for (float& v : row) v = static_cast<float>(v * f);
        }
        return sum;
      };
      if (norm() == 0) throw PhoneLoopError("phone " + std::to_string(p) + "'s transition matrix has an empty row");
      for (float& v : row)
        if (v != 0.0f && v < s.transitionFloor) v = static_cast<float>(s.transitionFloor);
      norm();
      for (int k = 0; k < 4; ++k) {
        int ltp = -logmathLog(row[k], s.logBase) >> kShift;
        if (ltp > 255) ltp = 255;
        tp_[p][j * 4 + k] = static_cast<uint8_t>(ltp);
      }
    }
  }
  // allphone_search_t keeps the language weight in an int32: 6.5 is 6 there
  const int lw = static_cast<int>(s.languageWeight);
  insertion_ = static_cast<int>(logmathLog(s.insertion, s.logBase) * lw) >> kShift;
  beam_ = logmathLog(s.beam, s.logBase) >> kShift;
  phoneBeam_ = logmathLog(s.phoneBeam, s.logBase) >> kShift;
}

std::vector<PhoneSegment> PhoneLoop::decode(const int16_t* scores, int frames, int* bestScore) const {
  const int n = phones();
  std::vector<Hmm> hmm(n);
  std::vector<History> history;
  history.reserve(static_cast<size_t>(std::max(frames, 0)) * n + 1);
  if (frames <= 0) return {};
  if (scores == nullptr) throw PhoneLoopError("no senone scores");
  // allphone_search_start: silence entered with score 0 and history 0 at frame 0
  hmm[silence_].in = 0;
  hmm[silence_].inHist = 0;
  hmm[silence_].frame = 0;
  for (int f = 0; f < frames; ++f) {
    const int16_t* row = scores + static_cast<size_t>(f) * nSenones_;
    // the active phones' senones only: pocketsphinx scores those and normalises them to their best
    // (its active list bridges gaps of more than 255 between senone ids with extra senones, which would
    // join the best too; context-independent senones are numbered first, 0..3 x phones - 1, so for
    // models of up to 85 phones there is no such gap)
    int norm = INT_MAX;
    for (int p = 0; p < n; ++p)
      if (hmm[p].frame == f)
        for (int id : senones_[p]) norm = std::min(norm, static_cast<int>(row[id]));
    int best = kWorst;
    for (int p = 0; p < n; ++p) {
      if (hmm[p].frame != f) continue;
      const auto& sen = senones_[p];
      int b = vitEval(hmm[p], tp_[p].data(), -(row[sen[0]] - norm), -(row[sen[1]] - norm), -(row[sen[2]] - norm));
      if (b > best) best = b;
    }
    // phmm_exit
    const int start = static_cast<int>(history.size());
    const int th = best + phoneBeam_;
    for (int p = 0; p < n; ++p) {
      if (hmm[p].frame != f) continue;
      if (hmm[p].best >= th) {
        history.push_back({f, p, hmm[p].outHist, hmm[p].out, insertion_});
        hmm[p].frame = f + 1;
      } else {
        hmm[p].clear();
      }
    }
    // phmm_trans: every phone follows every phone, with the insertion penalty
    for (int i = start; i < static_cast<int>(history.size()); ++i) {
      const int newscore = history[i].score + insertion_;
      if (!(newscore > best + beam_)) continue;
      for (int q = n - 1; q >= 0; --q) {  // pocketsphinx's successor list runs from the last phone
        if (newscore > hmm[q].in) {
          hmm[q].in = newscore;
          hmm[q].inHist = i;
          hmm[q].frame = f + 1;
        }
      }
    }
  }
  // allphone_backtrace at the last frame; index 0 is the root
  const int last = frames - 1;
  int idx = static_cast<int>(history.size()) - 1;
  int lastFrame = last;
  while (idx > 0) {
    if (history[idx].ef <= last) {
      lastFrame = history[idx].ef;
      break;
    }
    --idx;
  }
  if (idx < 0) return {};
  int best = INT32_MIN, bestIdx = -1, frm = lastFrame;
  while (frm == lastFrame && idx > 0) {
    frm = history[idx].ef;
    if (history[idx].score > best && frm == lastFrame) {
      best = history[idx].score;
      bestIdx = idx;
    }
    --idx;
  }
  if (bestIdx < 0) return {};
  if (bestScore) *bestScore = best;
  std::vector<PhoneSegment> segs;
  while (bestIdx > 0) {
    const History& h = history[bestIdx];
    PhoneSegment s;
    s.phone = h.phone;
    s.start = h.hist > 0 ? history[h.hist].ef + 1 : 0;
    s.end = h.ef;
    s.score = h.score - (h.hist > 0 ? history[h.hist].score : 0) - h.tscore;
    segs.push_back(s);
    bestIdx = h.hist;
  }
  std::reverse(segs.begin(), segs.end());
  return segs;
}

}  // namespace speech
}  // namespace knowbot

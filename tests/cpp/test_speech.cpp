// Unit tests of cpp/speech: the phone loop on senone scores whose best path is known.
#include <array>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "speech/phone_loop.hpp"

using namespace knowbot::speech;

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
  } catch (const PhoneLoopError&) {
    return true;
  }
  return false;
}

// Three phones (0 = silence, 1 = "a", 2 = "b"), senones 3p..3p+2, each state staying or moving on with
// probability 1/2: a stay and a move each cost -logmath_log(0.5) >> 10 = 6931 >> 10 = 6.
std::vector<std::array<int, 3>> senones() { return {{{0, 1, 2}}, {{3, 4, 5}}, {{6, 7, 8}}}; }
std::vector<std::array<float, 12>> transitions() {
  std::array<float, 12> t = {0.5f, 0.5f, 0, 0, 0, 0.5f, 0.5f, 0, 0, 0, 0.5f, 0.5f};
  return {t, t, t};
}

// frames x 9 scores: cost 0 for the senones of phone `who[f]`, 100 for the others
std::vector<int16_t> scoresFor(const std::vector<int>& who) {
  std::vector<int16_t> s(who.size() * 9, 100);
  for (size_t f = 0; f < who.size(); ++f)
    for (int j = 0; j < 3; ++j) s[f * 9 + who[f] * 3 + j] = 0;
  return s;
}

void testCosts() {
  PhoneLoop loop(senones(), transitions(), 0, 9);
  CHECK(loop.phones() == 3);
  // log(0.5) / log(1.0001) = -6931.8 -> -6931 (truncated), negated, >> 10: a cost of 6
  CHECK(loop.transitionCosts(1)[0] == 6);
  CHECK(loop.transitionCosts(1)[1] == 6);
  CHECK(loop.transitionCosts(1)[2] == 255);  // no skip
  // pip 1 costs nothing; pip 0.5 with language weight 6.5, which pocketsphinx's allphone search keeps as
  // the integer 6: (-6931 * 6) >> 10 = -41586 >> 10 = -41
  CHECK(loop.insertionPenalty() == 0);
  PhoneLoopSettings s;
  s.insertion = 0.5;
  CHECK(PhoneLoop(senones(), transitions(), 0, 9, s).insertionPenalty() == -41);
  s.languageWeight = 7.9;  // 7: (-6931 * 7) >> 10 = -48517 >> 10 = -48
  CHECK(PhoneLoop(senones(), transitions(), 0, 9, s).insertionPenalty() == -48);
  // beam 1e-60: log(1e-60) / log(1.0001) = -1381620.x -> >> 10 = -1350
  s.beam = 1e-60;
  CHECK(PhoneLoop(senones(), transitions(), 0, 9, s).beam() == -1350);
}

void testPath() {
  // silence for 4 frames, "a" for 5, "b" for 6, silence for 4
  std::vector<int> who;
  for (int i = 0; i < 4; ++i) who.push_back(0);
  for (int i = 0; i < 5; ++i) who.push_back(1);
  for (int i = 0; i < 6; ++i) who.push_back(2);
  for (int i = 0; i < 4; ++i) who.push_back(0);
  auto sc = scoresFor(who);
  PhoneLoopSettings s;
  s.insertion = 0.5;
  PhoneLoop loop(senones(), transitions(), 0, 9, s);
  int best = 0;
  auto segs = loop.decode(sc.data(), static_cast<int>(who.size()), &best);
  // the root (history entry 0) is silence's first frame, so the first segment starts at frame 0
  CHECK(segs.size() == 4);
  if (segs.size() == 4) {
    CHECK(segs[0].phone == 0 && segs[0].start == 0 && segs[0].end == 3);
    CHECK(segs[1].phone == 1 && segs[1].start == 4 && segs[1].end == 8);
    CHECK(segs[2].phone == 2 && segs[2].start == 9 && segs[2].end == 14);
    CHECK(segs[3].phone == 0 && segs[3].start == 15 && segs[3].end == 18);
    // every frame on a zero-cost senone: only transitions. A phone of n frames makes n transitions of
    // cost 6 (n - 3 stays, 2 moves between its states, 1 exit)
    CHECK(segs[1].score == -5 * 6);
    CHECK(segs[2].score == -6 * 6);
    // pocketsphinx's quirk, kept: the first segment (its predecessor is the root) does not subtract a
    // predecessor's score but does take off the insertion penalty it never paid
    CHECK(segs[0].score == -4 * 6 + 41);
    // the total: the acoustic scores plus the insertion penalty of the three phones entered after the first
    int sum = 0;
    for (const auto& g : segs) sum += g.score;
    CHECK(best == sum - 41 - 3 * 41);
  }
  // the scores are renormalised to the active phones' best senone: adding a constant to a frame's
  // scores changes nothing
  auto shifted = sc;
  for (size_t i = 9 * 6; i < 9 * 7; ++i) shifted[i] += 50;
  int best2 = 0;
  auto segs2 = loop.decode(shifted.data(), static_cast<int>(who.size()), &best2);
  CHECK(best2 == best && segs2.size() == segs.size());
  // no frames: no path
  CHECK(loop.decode(sc.data(), 0).empty());
}

void testInsertionPenalty() {
  // three frames where "a" beats "b" by 10 a senone: taken with a free insertion, not when two more
  // phones cost far more than the 90 gained
  std::vector<int> who = {0, 0, 0, 2, 2, 2, 1, 1, 1, 2, 2, 2, 0, 0, 0};
  auto sc = scoresFor(who);
  for (int f = 6; f < 9; ++f)  // "a" only slightly better than "b" there
    for (int j = 0; j < 3; ++j) sc[f * 9 + 6 + j] = 10;
  PhoneLoopSettings cheap, dear;
  cheap.insertion = 1.0;
  dear.insertion = 1e-3;  // (-69081 * 6) >> 10 = -405
  auto a = PhoneLoop(senones(), transitions(), 0, 9, cheap).decode(sc.data(), 15);
  auto b = PhoneLoop(senones(), transitions(), 0, 9, dear).decode(sc.data(), 15);
  CHECK(a.size() == 5);  // sil b a b sil
  // dear: no "a", and not even the closing silence (staying in "b" costs 3 x 100, a phone 405)
  CHECK(b.size() == 2);
  if (b.size() == 2) CHECK(b[1].phone == 2 && b[1].start == 3 && b[1].end == 14);
}

void testBadInput() {
  auto t = transitions();
  CHECK(throws([&] { PhoneLoop({}, {}, 0, 9); }));
  CHECK(throws([&] { PhoneLoop(senones(), {t[0]}, 0, 9); }));
  CHECK(throws([&] { PhoneLoop(senones(), t, 3, 9); }));
  CHECK(throws([&] { PhoneLoop(senones(), t, 0, 8); }));  // senone 8 out of range
  auto bad = t;
  bad[1][0] = -1.0f;
  CHECK(throws([&] { PhoneLoop(senones(), bad, 0, 9); }));
  auto empty = t;
  for (int k = 0; k < 4; ++k) empty[2][4 + k] = 0.0f;
  CHECK(throws([&] { PhoneLoop(senones(), empty, 0, 9); }));
  PhoneLoopSettings s;
  s.beam = 0;
  CHECK(throws([&] { PhoneLoop(senones(), t, 0, 9, s); }));
  PhoneLoop loop(senones(), t, 0, 9);
  CHECK(throws([&] { loop.decode(nullptr, 3); }));
}

int main() {
  testCosts();
  testPath();
  testInsertionPenalty();
  testBadInput();
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures ? 1 : 0;
}

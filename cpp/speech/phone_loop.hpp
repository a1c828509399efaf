// The unconstrained phone loop of the recogniser's rejection test, on senone scores already computed.
//
// The grammar pass scores every senone of every frame (pocketsphinx's compallsen) and can write those
// scores to a file (its senlogdir). The phone loop - every context-independent phone after every other,
// each a three-state left-to-right HMM - needs only the scores of the context-independent senones, so it
// need not score anything again: this is pocketsphinx's allphone search (allphone_search.c, with
// allphone_ci and no phone language model) run on those scores, the same arithmetic step by step, so that
// its segments and scores are the ones pocketsphinx's own phone loop gives on the same audio. Each frame's
// scores are renormalised to the best senone of the phones active in that frame, as pocketsphinx does when
// it scores only the active senones.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace knowbot {
namespace speech {

/** \brief A bad model or bad scores given to PhoneLoop. */
class PhoneLoopError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/** \brief One phone of the best path: CI phone index, first and last frame (inclusive), acoustic score
 *  (senone scores plus the HMM's transitions, without the phone insertion penalty), in pocketsphinx's
 *  units (log base 1.0001, shifted right by 10 bits). */
struct PhoneSegment {
  int phone = 0;
  int start = 0;
  int end = 0;
  int score = 0;
};

/** \brief The phone loop's settings in pocketsphinx's terms (its config names in brackets). */
struct PhoneLoopSettings {
  /** \brief HMM beam (beam), a probability in (0, 1]. */
  double beam = 1e-48;
  /** \brief Phone exit beam (pbeam), a probability in (0, 1]. */
  double phoneBeam = 1e-48;
  /** \brief Phone insertion probability (pip), in (0, 1]. */
  double insertion = 1.0;
  /** \brief Language weight (lw) applied to the insertion probability; pocketsphinx's allphone search
   *  keeps it as an integer (6.5 becomes 6), and so does this. */
  double languageWeight = 6.5;
  /** \brief Floor of non-zero transition probabilities (tmatfloor). */
  double transitionFloor = 1e-4;
  /** \brief Log base (logbase). */
  double logBase = 1.0001;
};

/** \brief The phone loop over a model's context-independent phones. */
class PhoneLoop {
 public:
  /** \brief Builds the loop.
   *  \param senones three senone ids per CI phone (its emitting states), ciPhones x 3.
   *  \param transitions each CI phone's transition matrix as probabilities, ciPhones x 3 x 4 (from state
   *         i to state j; state 3 is the exit), read from the model's transition_matrices.
   *  \param silence the CI index of the silence phone, where the loop starts.
   *  \param nSenones the model's senone count (every senone id must be below it).
   *  \throws PhoneLoopError on inconsistent sizes or ids. */
  PhoneLoop(const std::vector<std::array<int, 3>>& senones, const std::vector<std::array<float, 12>>& transitions,
            int silence, int nSenones, const PhoneLoopSettings& settings = {});

  /** \brief Decodes frames x nSenones senone scores (costs: 0 is the frame's best, larger is worse, as
   *  pocketsphinx writes them) and returns the best path's phones in time order (empty for no frames).
   *  \param bestScore if given, receives the path's total score. */
  std::vector<PhoneSegment> decode(const int16_t* scores, int frames, int* bestScore = nullptr) const;

  int phones() const { return static_cast<int>(senones_.size()); }
  int senoneCount() const { return nSenones_; }
  /** \brief The insertion penalty, beam and phone beam in score units. */
  int insertionPenalty() const { return insertion_; }
  int beam() const { return beam_; }
  int phoneBeam() const { return phoneBeam_; }
  /** \brief Transition costs of CI phone p (3 x 4, row-major; 255 is impossible). */
  const std::array<uint8_t, 12>& transitionCosts(int p) const { return tp_.at(p); }

 private:
  std::vector<std::array<int, 3>> senones_;
  std::vector<std::array<uint8_t, 12>> tp_;
  int silence_;
  int nSenones_;
  int insertion_;
  int beam_;
  int phoneBeam_;
};

}  // namespace speech
}  // namespace knowbot

// Frequent ordered labelled subtree mining, embedded or induced (the semantics of Zaki's TreeMiner and
// SLEUTH with -O): support is the number of trees that contain a pattern at least once.
#pragma once

#include <cstdint>
#include <vector>

#include "tasks/forest.hpp"

namespace knowbot {
namespace tasks {

/** \brief Parameters of mine(), by name.
 *
 *  - minSupport: a pattern is frequent when at least this many trees contain it (>= 1, default 1).
 *  - induced: false (default) mines embedded subtrees (a pattern edge maps to an ancestor-descendant pair),
 *    true induced ones (a pattern edge maps to a parent-child edge). Both are ordered: the left-to-right
 *    order of siblings (the preorder) is preserved.
 *  - maxSize: largest pattern, in nodes (0, the default, is no limit); minSize: smallest pattern reported
 *    (default 1; smaller patterns are still extended).
 *  - maxPatterns: stop after this many patterns and set MineResult::truncated (0, the default, is no limit).
 *  - trees: record the trees containing each pattern (default false).
 *  - embeddings: record every embedding of each pattern (default false; meant for small forests).
 *  - focus: a tree index; when >= 0 only the patterns occurring in that tree are mined (default -1). */
struct MinerParams {
  /** \brief Minimum number of trees containing a pattern (>= 1). */
  int minSupport = 1;
  /** \brief Induced (parent-child) instead of embedded (ancestor-descendant) subtrees. */
  bool induced = false;
  /** \brief Largest pattern in nodes; 0 is no limit. */
  int maxSize = 0;
  /** \brief Smallest pattern reported, in nodes (smaller ones are still grown); default 1. */
  int minSize = 1;
  /** \brief Stop after this many patterns; 0 is no limit. */
  int64_t maxPatterns = 0;
  /** \brief Record the trees that contain each pattern. */
  bool trees = false;
  /** \brief Record every embedding of each pattern (node images in the pattern's preorder). */
  bool embeddings = false;
  /** \brief When >= 0, only patterns that occur in this tree (an incremental update after adding it). */
  int focus = -1;
};

/** \brief A frequent pattern. */
struct Pattern {
  /** \brief Preorder code: labels, -1 for a step back up, no trailing -1s (Zaki's pattern form). */
  std::vector<int> code;
  /** \brief Number of nodes. */
  int size = 0;
  /** \brief Number of trees that contain the pattern. */
  int support = 0;
  /** \brief The trees that contain it, ascending (when MinerParams::trees). */
  std::vector<int> trees;
  /** \brief Every embedding, `size` global node indices each, the images of the pattern's nodes in its
   *  preorder (when MinerParams::embeddings). Embeddings of one tree are contiguous, trees ascending. */
  std::vector<int> embeddings;
};

/** \brief What mine() found. */
struct MineResult {
  /** \brief The frequent patterns in depth-first order of rightmost extension (a pattern before the
   *  patterns that extend it), single nodes by ascending label. */
  std::vector<Pattern> patterns;
  /** \brief True when maxPatterns stopped the search. */
  bool truncated = false;
};

/** \brief Mines the frequent ordered subtrees of a forest.
 *
 *  Patterns grow by rightmost extension (a new last node in preorder, attached to a node on the rightmost
 *  path); each occurrence keeps only the images of the rightmost path, and occurrences that agree on it
 *  are merged, so the work is proportional to distinct rightmost-path occurrences, not to embeddings.
 *  \throws std::invalid_argument when minSupport < 1, maxSize < 0 or the forest is inconsistent. */
MineResult mine(const Forest& forest, const MinerParams& params);

}  // namespace tasks
}  // namespace knowbot

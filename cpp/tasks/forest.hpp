// Forests of ordered labelled trees and Zaki's text format (TreeMiner / SLEUTH input).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace knowbot {
namespace tasks {

/** \brief Ordered labelled trees, each in preorder, concatenated into flat arrays.
 *
 *  Node v of the forest has label `label[v]` (>= 0) and parent `parent[v]` (a node of the same tree
 *  before v, or -1 for a root). Tree t holds nodes [start[t], start[t + 1]); `start` has one entry more
 *  than there are trees. `ids` keeps each tree's id from its file (its position when built in memory). */
struct Forest {
  /** \brief Label of every node. */
  std::vector<int> label;
  /** \brief Parent of every node (global index), -1 for roots. */
  std::vector<int> parent;
  /** \brief First node of each tree, plus the total number of nodes at the end. */
  std::vector<int> start{0};
  /** \brief Each tree's id (the first field of its line in Zaki's format). */
  std::vector<long long> ids;

  /** \brief Number of trees. */
  int trees() const { return static_cast<int>(start.size()) - 1; }
  /** \brief Number of nodes over all trees. */
  int nodes() const { return static_cast<int>(label.size()); }

  /** \brief Appends a tree given as a preorder code: labels (>= 0) and -1 for a step back up; trailing -1s
   *  may be left out. \throws std::invalid_argument on an empty code, a label below -1, or a step above
   *  the root (the message says which token). */
  void addCode(const std::vector<int>& code, long long id);
};

/** \brief A line of a forest file that is not a tree in Zaki's format. */
struct FormatError : std::invalid_argument {
  /** \brief The problem, with the 1-based line number it was found on. */
  FormatError(int line, const std::string& what)
      : std::invalid_argument("line " + std::to_string(line) + ": " + what), line(line) {}
  /** \brief 1-based line number. */
  int line;
};

/** \brief Parses Zaki's text format: one tree a line, `tid cid n t1 ... tn` where the n tokens are the
 *  preorder code (labels, -1 for a step back up). Blank lines are skipped.
 *  \throws FormatError naming the line: a count that differs from the tokens, a token that is not an
 *  integer, a code that steps above its root. */
Forest parseZaki(const std::string& text);

/** \brief Writes a forest in Zaki's format (`tid tid n code`), the inverse of parseZaki. */
std::string writeZaki(const Forest& forest);

/** \brief The preorder code of tree `tree` of the forest, without trailing -1s. */
std::vector<int> codeOf(const Forest& forest, int tree);

}  // namespace tasks
}  // namespace knowbot

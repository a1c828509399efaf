// Unit tests of cpp/tasks: Zaki's format and the frequent subtree miner on forests whose answers are known.
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tasks/forest.hpp"
#include "tasks/miner.hpp"

using namespace knowbot::tasks;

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

// The three trees of SLEUTH's README: 1(2, 3(4)); 2(1(2, 4), 2, 3); 1(3(2), 5(1(2, 3(4)))).
const char* kZakiExample =
    "0 0 7 1 2 -1 3 4 -1 -1\n"
    "1 1 11 2 1 2 -1 4 -1 -1 2 -1 3 -1\n"
    "\n"
    "2 2 15 1 3 2 -1 -1 5 1 2 -1 3 4 -1 -1 -1 -1\n";

std::string str(const std::vector<int>& code) {
  std::ostringstream o;
  for (size_t i = 0; i < code.size(); ++i) o << (i ? " " : "") << code[i];
  return o.str();
}

std::map<std::string, int> supports(const MineResult& r) {
  std::map<std::string, int> m;
  for (const auto& p : r.patterns) m[str(p.code)] = p.support;
  return m;
}

template <typename F>
bool throwsFormat(F f, int line) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.line == line;
  }
  return false;
}

void testParse() {
  Forest f = parseZaki(kZakiExample);
  CHECK(f.trees() == 3);
  CHECK(f.nodes() == 4 + 6 + 8);
  CHECK(f.ids[2] == 2);
  CHECK(f.parent[f.start[1] + 4] == f.start[1]);  // the second child 2 of tree 1 hangs from its root
  CHECK(str(codeOf(f, 0)) == "1 2 -1 3 4");          // trailing -1s dropped
  Forest g = parseZaki(writeZaki(f));
  CHECK(g.label == f.label && g.parent == f.parent && g.start == f.start);
  CHECK(throwsFormat([] { parseZaki("0 0 3 1 2\n"); }, 1));                 // count differs
  CHECK(throwsFormat([] { parseZaki("0 0 2 1 2\n1 1 3 1 -1 -1\n"); }, 2));  // steps above the root
  CHECK(throwsFormat([] { parseZaki("0 0 2 1 x\n"); }, 1));                 // not an integer
  CHECK(throwsFormat([] { parseZaki("0 0 1 -1\n"); }, 1));                  // starts with -1
  CHECK(throwsFormat([] { parseZaki("0 0 2 1 -2\n"); }, 1));                // bad token
  CHECK(throwsFormat([] { parseZaki("0 0\n"); }, 1));                       // too short
}

void testEmbeddedAndInduced() {
  Forest f = parseZaki(kZakiExample);
  MinerParams p;
  p.minSupport = 3;
  MineResult e = mine(f, p);
  auto s = supports(e);
  CHECK(s.count("1") && s["1"] == 3);
  CHECK(s.count("5") == 0);         // in one tree only
  CHECK(s.count("1 4") && s["1 4"] == 3);  // 4 below 1 in every tree, never as its child in two
  CHECK(s.count("1 2 -1 4") && s["1 2 -1 4"] == 3);
  CHECK(s.count("1 3") == 0);       // tree 1's 3 is not below a 1
  CHECK(s.count("1 4 -1 2") == 0);  // order matters: 2 is left of 4 everywhere
  for (const auto& pat : e.patterns) CHECK(pat.support >= 3);

  p.induced = true;
  auto si = supports(mine(f, p));
  CHECK(si.count("1 4") == 0);  // a child of 1 only in tree 1
  CHECK(si.count("1 2") && si["1 2"] == 3);
  p.minSupport = 1;
  si = supports(mine(f, p));
  CHECK(si["1 4"] == 1);
  CHECK(si["3 4"] == 2);
  CHECK(si["1 2 -1 3 4"] == 2);  // tree 0 itself and the subtree 1(2, 3(4)) of tree 2
}

void testRepeatedLabelsAndOptions() {
  Forest f;
  f.addCode({7, 7, 7}, 0);  // a chain 7-7-7
  f.addCode({7, 7, -1, 7}, 1);  // 7 with two children 7, 7
  MinerParams p;
  p.minSupport = 2;
  auto s = supports(mine(f, p));
  CHECK(s["7"] == 2 && s["7 7"] == 2);
  CHECK(s.count("7 7 7") == 0 && s.count("7 7 -1 7") == 0);  // a chain is not a fork: no node maps twice
  p.minSupport = 1;
  p.trees = true;
  p.embeddings = true;
  MineResult r = mine(f, p);
  s = supports(r);
  CHECK(s["7 7 7"] == 1 && s["7 7 -1 7"] == 1);
  for (const auto& pat : r.patterns) {
    if (str(pat.code) == "7 7") {
      CHECK(pat.trees == std::vector<int>({0, 1}));
      CHECK(pat.embeddings.size() == 2 * (3 + 2));  // three pairs in the chain, two in the fork
    }
    CHECK(pat.embeddings.size() % pat.size == 0);
  }
  p.maxSize = 2;
  for (const auto& pat : mine(f, p).patterns) CHECK(pat.size <= 2);
  p.maxSize = 0;
  p.minSize = 3;
  MineResult big = mine(f, p);
  CHECK(big.patterns.size() == 2);  // 7 7 7 and 7 7 -1 7, grown through the smaller ones
  for (const auto& pat : big.patterns) CHECK(pat.size == 3);
  p.minSize = 1;
  p.maxSize = 0;
  p.focus = 0;  // only the chain's patterns
  auto sf = supports(mine(f, p));
  CHECK(sf.count("7 7 7") && sf.count("7 7 -1 7") == 0 && sf["7 7"] == 2);
  p.focus = -1;
  p.maxSize = 0;
  p.maxPatterns = 2;
  MineResult t = mine(f, p);
  CHECK(t.truncated && t.patterns.size() == 2);
  p.minSupport = 0;
  bool threw = false;
  try {
    mine(f, p);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  CHECK(threw);
  Forest empty;
  p.minSupport = 1;
  CHECK(mine(empty, p).patterns.empty());
}

int main() {
  testParse();
  testEmbeddedAndInduced();
  testRepeatedLabelsAndOptions();
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}

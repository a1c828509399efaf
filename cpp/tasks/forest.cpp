#include "tasks/forest.hpp"

#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace knowbot {
namespace tasks {

void Forest::addCode(const std::vector<int>& code, long long id) {
  if (code.empty()) throw std::invalid_argument("empty tree code");
  if (code[0] < 0) throw std::invalid_argument("a tree code starts with a label, not " + std::to_string(code[0]));
  const int base = nodes();
  std::vector<int> stack;  // global indices of the path from the root to the current node
  for (size_t i = 0; i < code.size(); ++i) {
    const int tok = code[i];
    if (tok == -1) {
      if (stack.size() <= 1) {
        label.resize(base);
        parent.resize(base);
        throw std::invalid_argument("token " + std::to_string(i + 1) + " (-1) steps above the root");
      }
      stack.pop_back();
      continue;
    }
    if (tok < -1) {
      label.resize(base);
      parent.resize(base);
      throw std::invalid_argument("token " + std::to_string(i + 1) + " is " + std::to_string(tok) +
                                  ": labels are integers >= 0 and -1 steps back up");
    }
    parent.push_back(stack.empty() ? -1 : stack.back());
    label.push_back(tok);
    stack.push_back(nodes() - 1);
  }
  start.push_back(nodes());
  ids.push_back(id);
}

namespace {

bool parseInt(const std::string& s, long long& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  out = v;
  return true;
}

}  // namespace

Forest parseZaki(const std::string& text) {
  Forest f;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  std::vector<std::string> toks;
  std::vector<int> code;
  while (std::getline(in, line)) {
    ++lineNo;
    toks.clear();
    std::istringstream ls(line);
    std::string t;
    while (ls >> t) toks.push_back(t);
    if (toks.empty()) continue;
    if (toks.size() < 4)
      throw FormatError(lineNo, "a tree line is 'tid cid n code...' with n >= 1 code tokens, got " +
                                    std::to_string(toks.size()) + " tokens");
    long long tid = 0, cid = 0, n = 0;
    if (!parseInt(toks[0], tid) || !parseInt(toks[1], cid) || !parseInt(toks[2], n))
      throw FormatError(lineNo, "tid, cid and n must be integers");
    if (n != static_cast<long long>(toks.size()) - 3)
      throw FormatError(lineNo, "n is " + std::to_string(n) + " but " + std::to_string(toks.size() - 3) +
                                    " code tokens follow");
    code.clear();
    for (size_t i = 3; i < toks.size(); ++i) {
      long long v = 0;
      if (!parseInt(toks[i], v) || v < -1 || v > 2147483647LL)
        throw FormatError(lineNo, "token '" + toks[i] + "' is not a label (an integer >= 0) or -1");
      code.push_back(static_cast<int>(v));
    }
    try {
      f.addCode(code, tid);
    } catch (const std::invalid_argument& e) {
      throw FormatError(lineNo, e.what());
    }
  }
  return f;
}

std::vector<int> codeOf(const Forest& forest, int tree) {
  std::vector<int> code;
  const int a = forest.start.at(tree), b = forest.start.at(tree + 1);
  std::vector<int> stack;
  for (int v = a; v < b; ++v) {
    while (!stack.empty() && stack.back() != forest.parent[v]) {
      stack.pop_back();
      code.push_back(-1);
    }
    code.push_back(forest.label[v]);
    stack.push_back(v);
  }
  return code;
}

std::string writeZaki(const Forest& forest) {
  std::ostringstream out;
  for (int t = 0; t < forest.trees(); ++t) {
    const std::vector<int> code = codeOf(forest, t);
    const long long id = t < static_cast<int>(forest.ids.size()) ? forest.ids[t] : t;
    out << id << ' ' << id << ' ' << code.size();
    for (int c : code) out << ' ' << c;
    out << '\n';
  }
  return out.str();
}

}  // namespace tasks
}  // namespace knowbot

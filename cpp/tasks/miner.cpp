#include "tasks/miner.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace knowbot {
namespace tasks {

namespace {

/** Patterns deeper than this would make the depth-first recursion too deep. */
constexpr int kMaxRecursion = 4096;

/** The occurrences of one extension (attach depth d, frequent label f) of the current pattern. */
struct Bucket {
  int d = 0;
  int f = 0;
  int support = 0;
  int lastTree = -1;
  bool focus = false;  // has an occurrence in the focus tree
  std::vector<int> rows;
  std::vector<int> trees;
};

/** Maps an extension (d, f) to its bucket in the current level: a dense table when small, a hash otherwise. */
class SlotIndex {
 public:
  void init(int64_t depths, int64_t labels) {
    labels_ = labels;
    dense_ = depths * labels <= (int64_t(1) << 22);
    if (dense_) table_.assign(static_cast<size_t>(depths * labels), -1);
  }
  int get(int d, int f) const {
    const int64_t key = d * labels_ + f;
    if (dense_) return table_[static_cast<size_t>(key)];
    auto it = hash_.find(key);
    return it == hash_.end() ? -1 : it->second;
  }
  void set(int d, int f, int slot) {
    const int64_t key = d * labels_ + f;
    if (dense_) table_[static_cast<size_t>(key)] = slot;
    else hash_[key] = slot;
  }
  void reset(const std::vector<Bucket>& buckets, size_t n) {
    if (!dense_) {
      hash_.clear();
      return;
    }
    for (size_t i = 0; i < n; ++i) table_[static_cast<size_t>(buckets[i].d * labels_ + buckets[i].f)] = -1;
  }

 private:
  bool dense_ = true;
  int64_t labels_ = 0;
  std::vector<int> table_;
  std::unordered_map<int64_t, int> hash_;
};

/** One level of the depth-first search: the buckets of the current pattern's extensions. */
struct Level {
  std::vector<Bucket> buckets;  // the first `used` are live
  size_t used = 0;
  std::vector<int> minLo;
  std::vector<char> anyOk;
  /** allowed[d * nf + f]: label f may attach at rightmost-path depth d (the pattern without its last node
   *  had that extension frequent, or the last node's label and f form a frequent pair). */
  std::vector<char> allowed;
  /** frequent[d * nf + f]: this pattern's extension (d, f) is frequent. */
  std::vector<char> frequent;
};

class Miner {
 public:
  Miner(const Forest& f, const MinerParams& p) : f_(f), p_(p), full_(p.embeddings) {}

  MineResult run() {
    check();
    prepare();
    if (nf_ == 0) return std::move(out_);
    // single nodes: every node with a frequent label, in forest order
    Level& root = levels_[0];
    root.used = 0;
    for (int v = 0; v < f_.nodes(); ++v) {
      const int fi = freqIdx_[f_.label[v]];
      if (fi >= 0) add(root, 0, fi, nullptr, 0, v, treeOf_[v]);
    }
    sortLevel(root, 1);
    std::vector<int> code, rm{0};
    for (size_t i = 0; i < root.used && !stop_; ++i) {
      Bucket& b = root.buckets[i];
      if (!frequent(b)) continue;
      code.assign(1, freqLabel_[b.f]);
      if (!emit(code, 1, b)) break;
      if (p_.maxSize == 0 || p_.maxSize > 1) {
        if (prune_) {
          Level& next = levels_[1];
          next.allowed.assign(pairOk_.begin() + static_cast<long>(b.f) * ns_,
                              pairOk_.begin() + static_cast<long>(b.f + 1) * ns_);
        }
        grow(code, rm, 1, b.rows, 1);
      }
    }
    clearLevel(root);
    return std::move(out_);
  }

 private:
  const Forest& f_;
  MinerParams p_;
  bool full_;
  std::vector<int> scopeEnd_, treeOf_, freqIdx_, freqLabel_, nodeF_;
  int nf_ = 0;
  int ns_ = 1;  // stride of the (depth, label) tables: nf_ labels and a last column, always 0, for the rest
  bool prune_ = false;          // candidate pruning with the tables below
  std::vector<char> pairOk_;    // pairOk_[a * nf + b]: a pattern of two nodes, a over b, is frequent
  bool twoPass_ = false;        // count extensions before collecting occurrences (dense tables below)
  std::vector<int> count_, lastTree_;  // per (depth, frequent label): trees seen, last tree seen
  std::vector<char> focus_;            // per (depth, frequent label): seen in the focus tree
  std::vector<size_t> touched_;
  std::vector<Level> levels_;
  SlotIndex index_;
  MineResult out_;
  bool stop_ = false;

  void check() const {
    if (p_.minSupport < 1) throw std::invalid_argument("minSupport must be >= 1");
    if (p_.maxSize < 0) throw std::invalid_argument("maxSize must be >= 0");
    if (p_.maxPatterns < 0) throw std::invalid_argument("maxPatterns must be >= 0");
    const int n = f_.nodes();
    if (static_cast<int>(f_.parent.size()) != n) throw std::invalid_argument("label and parent sizes differ");
    if (f_.start.empty() || f_.start.front() != 0 || f_.start.back() != n)
      throw std::invalid_argument("start must begin at 0 and end at the number of nodes");
    for (int t = 0; t < f_.trees(); ++t) {
      const int a = f_.start[t], b = f_.start[t + 1];
      if (b <= a) throw std::invalid_argument("tree " + std::to_string(t) + " is empty");
      if (f_.parent[a] != -1) throw std::invalid_argument("tree " + std::to_string(t) + " does not start at a root");
      for (int v = a + 1; v < b; ++v)
        if (f_.parent[v] < a || f_.parent[v] >= v)
          throw std::invalid_argument("node " + std::to_string(v) + " has a parent outside its tree or after it");
    }
    for (int v = 0; v < n; ++v)
      if (f_.label[v] < 0) throw std::invalid_argument("node " + std::to_string(v) + " has a negative label");
  }

  void prepare() {
    const int n = f_.nodes();
    scopeEnd_.assign(n, 0);
    treeOf_.assign(n, 0);
    std::vector<int> size(n, 1), depth(n, 0);
    for (int v = n - 1; v >= 0; --v)
      if (f_.parent[v] >= 0) size[f_.parent[v]] += size[v];
    int maxDepth = 0, maxLabel = -1;
    for (int v = 0; v < n; ++v) {
      scopeEnd_[v] = v + size[v] - 1;
      depth[v] = f_.parent[v] >= 0 ? depth[f_.parent[v]] + 1 : 0;
      maxDepth = std::max(maxDepth, depth[v]);
      maxLabel = std::max(maxLabel, f_.label[v]);
    }
    int maxTree = 0;
    for (int t = 0; t < f_.trees(); ++t) {
      for (int v = f_.start[t]; v < f_.start[t + 1]; ++v) treeOf_[v] = t;
      maxTree = std::max(maxTree, f_.start[t + 1] - f_.start[t]);
    }
    // frequent labels: support over trees
    std::vector<int> count(maxLabel + 1, 0), last(maxLabel + 1, -1);
    for (int v = 0; v < n; ++v) {
      const int l = f_.label[v];
      if (last[l] != treeOf_[v]) {
        last[l] = treeOf_[v];
        ++count[l];
      }
    }
    freqIdx_.assign(maxLabel + 1, -1);
    for (int l = 0; l <= maxLabel; ++l)
      if (count[l] >= p_.minSupport) {
        freqIdx_[l] = nf_++;
        freqLabel_.push_back(l);
      }
    ns_ = nf_ + 1;
    nodeF_.assign(n, nf_);
    for (int v = 0; v < n; ++v)
      if (freqIdx_[f_.label[v]] >= 0) nodeF_[v] = freqIdx_[f_.label[v]];
    preparePairs(depth);
    // a pattern never has more nodes than the largest tree, nor a rightmost path longer than the deepest
    const int levels = std::min(maxTree, p_.maxSize > 0 ? p_.maxSize : maxTree) + 1;
    levels_.resize(static_cast<size_t>(levels));
    index_.init(maxDepth + 1, std::max(nf_, 1));
    const int64_t cells = static_cast<int64_t>(maxDepth + 1) * ns_;
    twoPass_ = cells <= (int64_t(1) << 22);
    if (twoPass_) {
      count_.assign(static_cast<size_t>(cells), 0);
      lastTree_.assign(static_cast<size_t>(cells), -1);
      focus_.assign(static_cast<size_t>(cells), 0);
    }
  }

  /** Frequent two-node patterns (a over b: an ancestor for embedded, the parent for induced mining), used to
   *  prune the labels that may attach below a pattern's last node. Skipped when the table or the count of
   *  ancestor pairs would be large (many frequent labels, very deep trees): mining is then unpruned. */
  void preparePairs(const std::vector<int>& depth) {
    const int n = f_.nodes();
    int64_t work = 0;
    for (int v = 0; v < n; ++v) work += p_.induced ? 1 : depth[v];
    prune_ = nf_ > 0 && nf_ <= 1024 && work <= 200000000LL;
    if (!prune_) return;
    const size_t cells = static_cast<size_t>(nf_) * ns_;
    std::vector<int> count(cells, 0), last(cells, -1);
    for (int v = 0; v < n; ++v) {
      const int b = nodeF_[v];
      if (b == nf_) continue;
      for (int u = f_.parent[v]; u >= 0; u = p_.induced ? -1 : f_.parent[u]) {
        const int a = nodeF_[u];
        if (a == nf_) continue;
        const size_t c = static_cast<size_t>(a) * ns_ + b;
        if (last[c] != treeOf_[v]) {
          last[c] = treeOf_[v];
          ++count[c];
        }
      }
    }
    pairOk_.assign(cells, 0);
    for (size_t c = 0; c < cells; ++c) pairOk_[c] = count[c] >= p_.minSupport;
  }

  /** Appends an occurrence in tree t to extension (d, fi): the first `keep` entries of `row`, then v. */
  void add(Level& lv, int d, int fi, const int* row, int keep, int v, int t) {
    int slot = index_.get(d, fi);
    if (slot < 0) {
      slot = static_cast<int>(lv.used);
      if (lv.used == lv.buckets.size()) lv.buckets.emplace_back();
      Bucket& nb = lv.buckets[lv.used++];
      nb.d = d;
      nb.f = fi;
      nb.support = 0;
      nb.lastTree = -1;
      nb.focus = false;
      nb.rows.clear();
      nb.trees.clear();
      index_.set(d, fi, slot);
    }
    Bucket& b = lv.buckets[static_cast<size_t>(slot)];
    const size_t at = b.rows.size();
    b.rows.resize(at + static_cast<size_t>(keep) + 1);
    int* out = b.rows.data() + at;
    for (int j = 0; j < keep; ++j) out[j] = row[j];
    out[keep] = v;
    if (t != b.lastTree) {
      b.lastTree = t;
      ++b.support;
      if (t == p_.focus) b.focus = true;
      if (p_.trees) b.trees.push_back(t);
    }
  }

  /** Orders the live buckets (label ascending, then deeper attachment first) and frees the index. */
  void sortLevel(Level& lv, int k) {
    index_.reset(lv.buckets, lv.used);
    std::sort(lv.buckets.begin(), lv.buckets.begin() + static_cast<long>(lv.used),
              [k](const Bucket& a, const Bucket& b) {
                return a.f != b.f ? a.f < b.f : (k - a.d) < (k - b.d);
              });
  }

  void clearLevel(Level& lv) {
    for (size_t i = 0; i < lv.used; ++i) {
      Bucket& b = lv.buckets[i];
      if (b.rows.capacity() > (1u << 20)) std::vector<int>().swap(b.rows);
      else b.rows.clear();
      b.trees.clear();
    }
    lv.used = 0;
  }

  bool frequent(const Bucket& b) const { return b.support >= p_.minSupport && (p_.focus < 0 || b.focus); }

  bool emit(const std::vector<int>& code, int size, const Bucket& b) {
    if (!frequent(b) || size < p_.minSize) return true;
    if (p_.maxPatterns > 0 && static_cast<int64_t>(out_.patterns.size()) >= p_.maxPatterns) {
      out_.truncated = true;
      stop_ = true;
      return false;
    }
    Pattern pat;
    pat.code = code;
    pat.size = size;
    pat.support = b.support;
    if (p_.trees) pat.trees = b.trees;
    if (full_) pat.embeddings = b.rows;
    out_.patterns.push_back(std::move(pat));
    return true;
  }

  /** Calls visit(d, fi, row, keep, v, tree) for every extension of the occurrences `rows` (stride as in
   *  grow) by a node v with frequent label fi attached at rightmost-path depth d for which ok[d * nf + fi]
   *  holds (all when ok is null); `keep` is how much of the row the new occurrence keeps. */
  template <typename Visit>
  void scan(Level& lv, const std::vector<int>& rm, const std::vector<int>& rows, int stride, const char* ok,
            Visit&& visit) {
    const int k = static_cast<int>(rm.size());
    lv.minLo.assign(static_cast<size_t>(k), 0);
    // the depths where some label may attach (all when ok is null); the deepest such depth
    lv.anyOk.assign(static_cast<size_t>(k), ok == nullptr ? 1 : 0);
    if (ok != nullptr)
      for (int d = 0; d < k; ++d)
        for (int f = 0; f < nf_ && !lv.anyOk[d]; ++f) lv.anyOk[d] = ok[static_cast<size_t>(d) * ns_ + f];
    const int* prev = nullptr;
    const size_t n = rows.size();
    for (size_t i = 0; i < n; i += static_cast<size_t>(stride)) {
      const int* row = rows.data() + i;
      const int t = treeOf_[row[0]];
      int c = 0;  // rows agree on their first c rightmost-path images (rightmost-path mode only)
      if (!full_ && prev != nullptr)
        while (c < k && row[c] == prev[c]) ++c;
      for (int d = 0; d < k; ++d) {
        const int x = full_ ? row[rm[d]] : row[d];
        const int hi = scopeEnd_[x];
        const int lo = d == k - 1 ? x + 1 : scopeEnd_[full_ ? row[rm[d + 1]] : row[d + 1]] + 1;
        int top = hi;
        if (!full_) {
          // rows sharing images 0..d attach at d to suffixes of the same range: visit only what is new
          if (d < c) {
            top = std::min(hi, lv.minLo[d] - 1);
            lv.minLo[d] = std::min(lv.minLo[d], lo);
          } else {
            lv.minLo[d] = lo;
          }
        }
        if (!lv.anyOk[d]) continue;
        const int keep = full_ ? stride : d + 1;
        const int* nodeF = nodeF_.data();
        const int* scope = scopeEnd_.data();
        if (ok != nullptr) {  // the last column of ok is 0: labels that are not frequent never pass
          const char* okd = ok + static_cast<size_t>(d) * ns_;
          if (p_.induced) {
            for (int v = lo; v <= top; v = scope[v] + 1)
              if (okd[nodeF[v]]) visit(d, nodeF[v], row, keep, v, t);
          } else {
            for (int v = lo; v <= top; ++v)
              if (okd[nodeF[v]]) visit(d, nodeF[v], row, keep, v, t);
          }
        } else if (p_.induced) {
          for (int v = lo; v <= top; v = scope[v] + 1)
            if (nodeF[v] != nf_) visit(d, nodeF[v], row, keep, v, t);
        } else {
          for (int v = lo; v <= top; ++v)
            if (nodeF[v] != nf_) visit(d, nodeF[v], row, keep, v, t);
        }
      }
      prev = row;
    }
  }

  /** Extends the pattern (code, rightmost path rm as pattern-node indices, size) whose occurrences are
   *  `rows` (stride: size when recording embeddings, else rm.size()). With small label tables the
   *  extensions are counted first and only the frequent ones collect their occurrences. */
  void grow(const std::vector<int>& code, const std::vector<int>& rm, int size, const std::vector<int>& rows,
            int stride) {
    if (size >= kMaxRecursion)
      throw std::invalid_argument("a frequent pattern grew past " + std::to_string(kMaxRecursion) +
                                  " nodes: set maxSize or raise minSupport");
    if (static_cast<size_t>(size) >= levels_.size()) return;
    Level& lv = levels_[static_cast<size_t>(size)];
    lv.used = 0;
    const int k = static_cast<int>(rm.size());
    const char* allowed = prune_ ? lv.allowed.data() : nullptr;
    if (twoPass_) {
      touched_.clear();
      scan(lv, rm, rows, stride, allowed, [this](int d, int fi, const int*, int, int, int t) {
        const size_t cell = static_cast<size_t>(d) * ns_ + fi;
        if (lastTree_[cell] != t) {
          if (lastTree_[cell] < 0) touched_.push_back(cell);
          lastTree_[cell] = t;
          ++count_[cell];
          if (t == p_.focus) focus_[cell] = 1;
        }
      });
      lv.frequent.assign(static_cast<size_t>(k) * ns_, 0);
      bool any = false;
      for (size_t cell : touched_) {
        if (count_[cell] >= p_.minSupport && (p_.focus < 0 || focus_[cell])) {
          lv.frequent[cell] = 1;
          any = true;
        }
        count_[cell] = 0;
        lastTree_[cell] = -1;
        focus_[cell] = 0;
      }
      if (any)  // collect the occurrences of the frequent extensions only
        scan(lv, rm, rows, stride, lv.frequent.data(),
           [this, &lv](int d, int fi, const int* row, int keep, int v, int t) { add(lv, d, fi, row, keep, v, t); });
      sortLevel(lv, k);
    } else {
      scan(lv, rm, rows, stride, allowed,
           [this, &lv](int d, int fi, const int* row, int keep, int v, int t) { add(lv, d, fi, row, keep, v, t); });
      sortLevel(lv, k);
      if (prune_) {
        lv.frequent.assign(static_cast<size_t>(k) * ns_, 0);
        for (size_t i = 0; i < lv.used; ++i)
          if (frequent(lv.buckets[i]))
            lv.frequent[static_cast<size_t>(lv.buckets[i].d) * ns_ + lv.buckets[i].f] = 1;
      }
    }
    std::vector<int> childCode, childRm;
    for (size_t i = 0; i < lv.used && !stop_; ++i) {
      Bucket& b = lv.buckets[i];
      if (!frequent(b)) continue;
      childCode = code;
      for (int up = k - 1; up > b.d; --up) childCode.push_back(-1);
      childCode.push_back(freqLabel_[b.f]);
      if (!emit(childCode, size + 1, b)) break;
      if ((p_.maxSize == 0 || size + 1 < p_.maxSize) && static_cast<size_t>(size + 1) < levels_.size()) {
        childRm.assign(rm.begin(), rm.begin() + b.d + 1);
        childRm.push_back(size);
        if (prune_) {
          // P + (d, x) + (d', y) without x is P + (d', y) for d' <= d; below x, the pair (x, y) must be frequent
          Level& next = levels_[static_cast<size_t>(size + 1)];
          next.allowed.assign(lv.frequent.begin(), lv.frequent.begin() + static_cast<long>(b.d + 1) * ns_);
          next.allowed.insert(next.allowed.end(), pairOk_.begin() + static_cast<long>(b.f) * ns_,
                              pairOk_.begin() + static_cast<long>(b.f + 1) * ns_);
        }
        grow(childCode, childRm, size + 1, b.rows, full_ ? size + 1 : b.d + 2);
      }
    }
    clearLevel(lv);
  }
};

}  // namespace

MineResult mine(const Forest& forest, const MinerParams& params) { return Miner(forest, params).run(); }

}  // namespace tasks
}  // namespace knowbot

#include "core/forest/forest.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <emmintrin.h>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <tuple>
#include <mutex>
#include <numeric>
#include <opencv2/core.hpp>
#include <random>

#include "core/distributed/collective_batch.h"
#include "core/distributed/communicator.h"
#include "core/error/errors.h"
#include "core/forest/sharded_training.h"
#include "core/memory/huge_pages.h"

namespace tof::forest {
namespace {

double entropy(const std::vector<double>& h, double total) {
  if (total <= 0) return 0;
  double e = 0;
  for (double v : h)
    if (v > 0) {
      const double p = v / total;
      e -= p * std::log2(p);
    }
  return e;
}

/// The features transposed (one row per feature), in blocks on all cores.
cv::Mat transposeParallel(const cv::Mat& m) {
  cv::Mat t = memory::hugePageMat(m.cols, m.rows, CV_32FC1);
  constexpr int kBlock = 64;
  tbb::parallel_for(tbb::blocked_range<int>(0, (m.rows + kBlock - 1) / kBlock), [&](const tbb::blocked_range<int>& r) {
    for (int b = r.begin(); b != r.end(); ++b) {
      const int r0 = b * kBlock, r1 = std::min(m.rows, r0 + kBlock);
      for (int c0 = 0; c0 < m.cols; c0 += kBlock) {
        const int c1 = std::min(m.cols, c0 + kBlock);
        for (int i = r0; i < r1; ++i) {
          const float* src = m.ptr<float>(i);
          for (int j = c0; j < c1; ++j) t.ptr<float>(j)[i] = src[j];
        }
      }
    }
  });
  return t;
}

/// Whether a node fills its candidates' histograms example by example rather than candidate by
/// candidate; `density`: its examples per row of the span they lie in.
bool histogramsByExample(int tries, int cols, double density) {
  // Two ways to fill the histograms, with the same sums in the same order. Candidate by
  // candidate reads a candidate's column at the node's examples: a cache line per example and
  // candidate once the examples are sparser than one per line (deep nodes). Example by
  // example reads each example's row once for all candidates: its lines, at most one per
  // candidate. The second wins where it reads under half the lines (measured: 200k x 100 rows
  // with 10 candidates, 20k x 400 with 400 and 20k x 2000 with 400; by example throughout is
  // 8 % slower on the first, by candidate throughout 1.5x slower on the other two).
  const double rowLines = std::min(cols / 16.0, static_cast<double>(tries));
  const double columnLines = tries * std::min(1.0, 1.0 / (16.0 * density));
  return 2 * rowLines < columnLines;
}

/// The features transposed, made once, before training where the root nodes read columns, else
/// on first use (whichever tree asks first): nodes that visit their examples row by row never
/// read it, so pixel training with many candidates per node mostly skips the copy (7.5 ms and
/// 32 MB for 20k pixels x 400 functions).
class LazyColumns {
 public:
  /// `now`: transpose at once, on every core (the root nodes will read columns).
  LazyColumns(const cv::Mat& features, bool now) : features_(features) {
    if (now) get();
  }
  const cv::Mat& get() {
    // Isolated: while waiting for its blocks this thread must not pick up another tree's task,
    // which could ask for the columns again from inside the call_once.
    std::call_once(once_, [&] { tbb::this_task_arena::isolate([&] { columns_ = transposeParallel(features_); }); });
    return columns_;
  }

 private:
  const cv::Mat& features_;
  std::once_flag once_;
  cv::Mat columns_;
};

/// A node's examples as its threshold search reads them: idx[begin, begin + n) of this process's
/// rows of the tree, `nAll` examples on all processes together, of which `first` lie on the
/// processes before this one (every process holds a contiguous block of the rows, in rank
/// order, so the node's examples in global row order are the processes' in turn); their labels
/// as slots of the classes present at the node, and those classes' weights and weighted counts.
struct NodeExamples {
  int begin, n;
  long first, nAll;
  const int* candidates;
  int tries;
  const int* label;
  const double* weight;
  const double* nodeHist;
  const double* const* sumOf;  ///< per class slot: sumOf[k] = k of its weights added one by one
  size_t Cn;
  double total, parentEntropy;

  /// The information gain of sending the class weights `l` (summing to `wl`) left and the rest
  /// right; `r` (Cn long) receives the right side's weights.
  double splitGain(const std::vector<double>& l, double wl, std::vector<double>& r) const {
    for (size_t c = 0; c < Cn; ++c) r[c] = nodeHist[c] - l[c];
    const double wr = total - wl;
    return parentEntropy - (wl / total) * entropy(l, wl) - (wr / total) * entropy(r, wr);
  }
};

/// The histogram search's bin edges for one candidate from (a sample of) its values at a node:
/// with at most `bins` distinct values one edge between each two neighbours, so that the search
/// is exact, else at the quantiles of the values, a tie collapsing its edges. An edge lies half
/// way between the two values it separates (always above the lower one, so `value < edge` sends
/// the lower values left). NaN values go right of every edge; if there are any, the last edge is
/// the largest float, which sends every finite value left: "missing or not" is a split of its
/// own (a bin of its own, as in LightGBM), and no other edge lies above the largest value.
/// Edges are finite (a model file cannot store infinity). Writes at most bins - 1 strictly
/// increasing edges, returns their count; reorders `values`.
int histogramEdges(float* values, int count, int bins, float* edges) {
  float* const end = std::remove_if(values, values + count, [](float v) { return v != v; });
  const int m = static_cast<int>(end - values);
  const bool missing = m < count;
  if (missing) --bins;  // the last edge is the NaNs'
  std::sort(values, end);
  int e = 0;
  const auto edgeBetween = [&](float lo, float hi) {
    float mid = 0.5f * lo + 0.5f * hi;
    if (!(mid > lo)) mid = hi;  // neighbouring floats (or an infinite lo): the upper value itself
    mid = std::min(mid, FLT_MAX);  // hi = +inf: the same finite values go left
    if (mid > lo && (e == 0 || mid > edges[e - 1])) edges[e++] = mid;
  };
  int distinct = m > 0;
  for (int i = 1; i < m && distinct <= bins; ++i) distinct += values[i] != values[i - 1];
  if (distinct <= bins) {
    for (int i = 1; i < m; ++i)
      if (values[i] != values[i - 1]) edgeBetween(values[i - 1], values[i]);
  } else {
    for (int b = 1; b < bins; ++b) {
      const int p = static_cast<int>(static_cast<long>(b) * m / bins);
      const float x = values[p];
      if (!(x > values[0])) continue;
      edgeBetween(*(std::lower_bound(values, values + p, x) - 1), x);  // the largest value below x
    }
  }
  if (missing && m > 0 && (e == 0 || edges[e - 1] < FLT_MAX)) edges[e++] = FLT_MAX;
  return e;
}

struct Builder {
  const TabularData& data;
  LazyColumns& columns;  ///< the features transposed: one row per feature, so a node's values of one feature are close in memory
  const ForestSettings& s;
  const std::vector<double>& classWeight;
  /// Per class, weightSums[c][k]: k of its weights added one after the other, the value a
  /// histogram cell holding k examples of the class reaches when they are added one by one, as
  /// one process on all the examples adds them: from the summed integer counts every process
  /// finds the same sums, and the forest's.
  const std::vector<std::vector<double>>& weightSums;
  const JobControl& job;
  distributed::Communicator& comm;  ///< the processes growing this tree together (each with its rows)
  int cols;                         ///< feature columns (a process may hold no rows)
  std::mt19937_64 rng;
  Tree tree;
  std::vector<int> idx;

  int makeLeaf(const std::vector<double>& hist, double total, long samples) {
    std::vector<float> dist(hist.size());
    for (size_t c = 0; c < hist.size(); ++c) dist[c] = total > 0 ? static_cast<float>(hist[c] / total) : 0.0f;
    tree.leaves.push_back(std::move(dist));
    Node n;
    n.leaf = static_cast<int>(tree.leaves.size() - 1);
    n.samples = static_cast<int>(samples);
    tree.nodes.push_back(n);
    return static_cast<int>(tree.nodes.size() - 1);
  }

  /// out[i] = the value of feature featureOf(i) at the node's example of global position at[i]
  /// (0..nAll), on every process: each value is read where its example is and the values' bits
  /// summed as integers (the other processes add zero), so every process gets them exactly.
  template <class FeatureOf, class PositionOf>
  void valuesAt(const NodeExamples& x, size_t m, FeatureOf&& featureOf, PositionOf&& at, float* out) {
    if (comm.size() == 1) {
      for (size_t i = 0; i < m; ++i)
        out[i] = data.features.ptr<float>(idx[static_cast<size_t>(x.begin + at(i))])[featureOf(i)];
      return;
    }
    std::vector<std::int64_t> bits(m, 0);
    for (size_t i = 0; i < m; ++i) {
      const long p = at(i) - x.first;
      if (p < 0 || p >= x.n) continue;
      std::uint32_t b;
      const float v = data.features.ptr<float>(idx[static_cast<size_t>(x.begin + p)])[featureOf(i)];
      std::memcpy(&b, &v, sizeof b);
      bits[i] = b;
    }
    comm.allreduceSum(bits.data(), m);
    for (size_t i = 0; i < m; ++i) {
      const auto b = static_cast<std::uint32_t>(bits[i]);
      std::memcpy(out + i, &b, sizeof b);
    }
  }

  /// Integer example counts per (cell, class slot), summed over the processes: exact in any
  /// order, so every process, and one process alone, sees the same numbers. False: another
  /// process has the sums and scores them (reduce-scatter, CollectiveBatch), then shareBest.
  bool reduceCounts(std::vector<std::int64_t>& counts) {
    return comm.size() == 1 || comm.reduceToOwner(counts.data(), counts.size());
  }
  /// The split the process that scored the node chose, on every process.
  void shareBest(bool mine, double& gain, int& feature, float& threshold) {
    if (comm.size() == 1 || !comm.ownersOnly()) return;
    std::int64_t best[3] = {0, feature, 0};
    std::memcpy(&best[0], &gain, sizeof gain);
    std::uint32_t t;
    std::memcpy(&t, &threshold, sizeof t);
    best[2] = t;
    comm.shareFromOwner(best, 3, mine);
    std::memcpy(&gain, &best[0], sizeof gain);
    feature = static_cast<int>(best[1]);
    t = static_cast<std::uint32_t>(best[2]);
    std::memcpy(&threshold, &t, sizeof t);
  }

  /// The histogram threshold search at one node: per candidate, bin edges from an evenly spread
  /// sample of the node's values (every example when it has at most 16 x bins), the node's
  /// class counts per bin, and a left-to-right sweep scoring every edge by information gain.
  /// No random draw: the forest depends on the seed only through the rows and candidates drawn.
  /// Read by candidate (a column) or by example (a row for all candidates) as the random search
  /// decides; both count the same examples, so give the same splits.
  bool histogramSearch(const NodeExamples& x, bool byExample, double& bestGain, int& bestFeature, float& bestThreshold) {
    const int n = x.n, tries = x.tries, B = s.histogramBins;
    const size_t Cn = x.Cn;
    const int S = static_cast<int>(std::min<long>(x.nAll, 16L * B));
    std::vector<long> pos(static_cast<size_t>(S));
    for (int i = 0; i < S; ++i) pos[static_cast<size_t>(i)] = (2L * i + 1) * x.nAll / (2L * S);
    // At most min(B, S) - 1 edges a candidate, padded with +inf to P - 1 (a power of two less
    // one): an example's bin, the number of edges at or below its value (NaN: all P - 1, right of
    // every real edge, as in prediction), is then a branch-free binary search of log2 P steps.
    int P = 2;
    while (P < std::min(B, S)) P *= 2;
    const auto M = static_cast<size_t>(P - 1);
    std::vector<float> edges(static_cast<size_t>(tries) * M, INFINITY);
    std::vector<int> edgeCount(static_cast<size_t>(tries), 0);
    const auto binOf = [P](const float* t, float v) {
      int b = 0;
      for (int step = P >> 1; step > 0; step >>= 1) b += !(v < t[b + step - 1]) ? step : 0;
      return b;
    };
    // The sample: candidate k's values at the positions, k by k.
    std::vector<float> sampled(static_cast<size_t>(tries) * static_cast<size_t>(S));
    valuesAt(
        x, sampled.size(), [&](size_t i) { return x.candidates[i / static_cast<size_t>(S)]; },
        [&](size_t i) { return pos[i % static_cast<size_t>(S)]; }, sampled.data());
    std::vector<int> active;  // candidates with an edge (a constant or all-NaN one has none)
    for (int k = 0; k < tries; ++k) {
      edgeCount[static_cast<size_t>(k)] =
          histogramEdges(sampled.data() + static_cast<size_t>(k) * static_cast<size_t>(S), S, B, edges.data() + static_cast<size_t>(k) * M);
      if (edgeCount[static_cast<size_t>(k)] > 0) active.push_back(k);
    }
    std::vector<std::int64_t> counts(static_cast<size_t>(tries) * static_cast<size_t>(P) * Cn, 0);
    const auto cellOf = [&](int k, int b) { return (static_cast<size_t>(k) * static_cast<size_t>(P) + static_cast<size_t>(b)) * Cn; };
    const auto rowOf = [&](int i) { return data.features.ptr<float>(idx[static_cast<size_t>(x.begin + i)]); };
    if (n > 0 && !byExample) {
      for (int k : active) {
        const float* col = columns.get().ptr<float>(x.candidates[k]);
        const float* t = edges.data() + static_cast<size_t>(k) * M;
        for (int i = 0; i < n; ++i) ++counts[cellOf(k, binOf(t, col[idx[static_cast<size_t>(x.begin + i)]])) + static_cast<size_t>(x.label[i])];
      }
    } else if (n > 0) {
      const size_t rowBytes = data.features.step[0];
      for (int i = 0; i < n; ++i) {
        const float* row = rowOf(i);
        if (i + 2 < n) {  // the row after next, whole, as the random search does
          const char* ahead = reinterpret_cast<const char*>(rowOf(i + 2));
          for (size_t off = 0; off < rowBytes; off += 64) __builtin_prefetch(ahead + off);
        }
        const auto lab = static_cast<size_t>(x.label[i]);
        for (int k : active) ++counts[cellOf(k, binOf(edges.data() + static_cast<size_t>(k) * M, row[x.candidates[k]])) + lab];
      }
    }
    const bool mine = reduceCounts(counts);
    std::vector<double> l(Cn), r(Cn);
    for (int k : active) {
      if (!mine) break;  // another process scores this node
      const float* t = edges.data() + static_cast<size_t>(k) * M;
      std::fill(l.begin(), l.end(), 0.0);
      double wl = 0;
      long nl = 0;
      for (int j = 0; j < edgeCount[static_cast<size_t>(k)]; ++j) {
        long inBin = 0;
        for (size_t c = 0; c < Cn; ++c) inBin += counts[cellOf(k, j) + c];
        if (inBin == 0) continue;  // an empty bin: the same split as the edge before
        for (size_t c = 0; c < Cn; ++c) {
          const double w = x.sumOf[c][counts[cellOf(k, j) + c]];  // the bin's weights, added one by one
          l[c] += w;
          wl += w;
        }
        nl += inBin;
        if (nl < s.minSamplesLeaf || x.nAll - nl < s.minSamplesLeaf) continue;
        const double gain = x.splitGain(l, wl, r);
        if (gain > bestGain) {
          bestGain = gain;
          bestFeature = x.candidates[k];
          bestThreshold = t[j];
        }
      }
    }
    return mine;
  }

  /// The seed's random threshold search at one node: per candidate k its thresholds (the
  /// feature's values at randomly chosen examples of the node; NaN ones dropped, the rest sorted,
  /// padded with +inf to ST) and its class counts per bin: bin b holds the examples with exactly b
  /// thresholds at or below their value (b = ST also takes NaN, which goes right of every
  /// threshold), so the left side of threshold t is bins 0..t.
  bool randomSearch(const NodeExamples& x, bool byExample, double& bestGain, int& bestFeature, float& bestThreshold) {
    const int n = x.n, tries = x.tries, ST = s.thresholds;
    const size_t Cn = x.Cn;
    const auto SB = static_cast<size_t>(ST + 1);
    std::vector<float> thresholds(static_cast<size_t>(tries * ST));
    std::vector<int> finite(static_cast<size_t>(tries));
    std::vector<std::int64_t> counts(static_cast<size_t>(tries) * SB * Cn, 0);
    // The examples the thresholds come from, drawn candidate by candidate (the generator's
    // sequence is the same on every process: it depends on the node's size, not on its rows).
    std::uniform_int_distribution<int> pick(0, static_cast<int>(x.nAll - 1));
    std::vector<long> at(thresholds.size());
    for (auto& a : at) a = pick(rng);
    valuesAt(
        x, at.size(), [&](size_t i) { return x.candidates[i / static_cast<size_t>(ST)]; }, [&](size_t i) { return at[i]; },
        thresholds.data());
    for (int k = 0; k < tries; ++k) {
      float* t = thresholds.data() + static_cast<size_t>(k * ST);
      const int T = static_cast<int>(std::remove_if(t, t + ST, [](float v) { return v != v; }) - t);
      std::sort(t, t + T);
      std::fill(t + T, t + ST, INFINITY);  // !(v < inf) only for v = inf or NaN: right of every real threshold too
      finite[static_cast<size_t>(k)] = T;
    }
    if (n > 0 && byExample) {
      // Four candidates at a time: their thresholds transposed (j-th threshold of four candidates
      // side by side; past the last candidate +inf), so an example's bins come from ST SSE
      // comparisons, !(v < t) being "not less than", true for NaN as well.
      const int blocks = (tries + 3) / 4;
      std::vector<float> byBlock(static_cast<size_t>(blocks * ST * 4));
      std::vector<int> column(x.candidates, x.candidates + tries);  // padded with column 0
      column.resize(static_cast<size_t>(blocks * 4), 0);
      for (int kb = 0; kb < blocks; ++kb)
        for (int j = 0; j < ST; ++j)
          for (int q = 0; q < 4; ++q) {
            const int k = 4 * kb + q;
            byBlock[static_cast<size_t>((kb * ST + j) * 4 + q)] = k < tries ? thresholds[static_cast<size_t>(k * ST + j)] : INFINITY;
          }
      const size_t rowBytes = data.features.step[0];
      for (int i = 0; i < n; ++i) {
        const float* row = data.features.ptr<float>(idx[static_cast<size_t>(x.begin + i)]);
        if (i + 2 < n) {  // the row after next, whole: its lines are read in random order
          const char* ahead = data.features.ptr<char>(idx[static_cast<size_t>(x.begin + i + 2)]);
          for (size_t off = 0; off < rowBytes; off += 64) __builtin_prefetch(ahead + off);
        }
        const auto lab = static_cast<size_t>(x.label[i]);
        for (int kb = 0; kb < blocks; ++kb) {
          const int* c = column.data() + 4 * kb;
          const __m128 v = _mm_setr_ps(row[c[0]], row[c[1]], row[c[2]], row[c[3]]);
          const float* t = byBlock.data() + static_cast<size_t>(kb * ST * 4);
          __m128i b = _mm_setzero_si128();
          for (int j = 0; j < ST; ++j) b = _mm_sub_epi32(b, _mm_castps_si128(_mm_cmpnlt_ps(v, _mm_loadu_ps(t + 4 * j))));  // mask -1: +1
          alignas(16) int bin[4];
          _mm_store_si128(reinterpret_cast<__m128i*>(bin), b);
          for (int q = 0; q < 4 && 4 * kb + q < tries; ++q)
            ++counts[(static_cast<size_t>(4 * kb + q) * SB + static_cast<size_t>(bin[q])) * Cn + lab];
        }
      }
    } else if (n > 0) {
      for (int k = 0; k < tries; ++k) {
        const float* col = columns.get().ptr<float>(x.candidates[k]);
        const float* t = thresholds.data() + static_cast<size_t>(k * ST);
        std::int64_t* kcounts = counts.data() + static_cast<size_t>(k) * SB * Cn;
        for (int i = 0; i < n; ++i) {
          const float v = col[idx[static_cast<size_t>(x.begin + i)]];
          int b = 0;
          if (ST == 5)  // the seed's: unrolled
            b = !(v < t[0]) + !(v < t[1]) + !(v < t[2]) + !(v < t[3]) + !(v < t[4]);
          else
            for (int j = 0; j < ST; ++j) b += !(v < t[j]);  // NaN: right of every threshold
          ++kcounts[static_cast<size_t>(b) * Cn + static_cast<size_t>(x.label[i])];
        }
      }
    }
    const bool mine = reduceCounts(counts);

    std::vector<double> l(Cn), r(Cn);
    for (int k = 0; k < tries && mine; ++k) {  // !mine: another process scores this node
      const float* t = thresholds.data() + static_cast<size_t>(k * ST);
      const std::int64_t* kcounts = counts.data() + static_cast<size_t>(k) * SB * Cn;
      const int T = finite[static_cast<size_t>(k)];
      std::fill(l.begin(), l.end(), 0.0);
      double wl = 0;
      long nl = 0;
      for (int j = 0; j < T; ++j) {
        for (size_t c = 0; c < Cn; ++c) {
          const std::int64_t v = kcounts[static_cast<size_t>(j) * Cn + c];
          const double w = x.sumOf[c][v];  // the bin's weights, added one by one
          l[c] += w;
          wl += w;
          nl += v;
        }
        if (j + 1 < T && t[j] == t[j + 1]) continue;
        if (nl < s.minSamplesLeaf || x.nAll - nl < s.minSamplesLeaf) continue;
        const double gain = x.splitGain(l, wl, r);
        if (gain > bestGain) {
          bestGain = gain;
          bestFeature = x.candidates[k];
          bestThreshold = t[j];
        }
      }
    }
    return mine;
  }

  /// Makes the node for idx[begin, end) (this process's examples of it): a leaf, or a split whose
  /// children are still to be made (their ranges are returned in `split`). Every process of
  /// `comm` makes the same node: the class counts and the candidates' counts are summed over
  /// them, integers, and a node's weighted class histogram is count x weight per class, so the
  /// figures do not depend on how the examples are spread. Returns the node's index.
  int makeNode(int begin, int end, int depth, int& split) {
    split = -1;
    job.checkCancelled();
    tree.depth = std::max(tree.depth, depth);
    if (comm.size() > 1) comm.setLevel(depth);  // traffic by level (a world of one is shared by threads)
    const int C = data.classes;
    const auto Cs = static_cast<size_t>(C);
    std::vector<std::int64_t> classCount(Cs, 0);
    for (int i = begin; i < end; ++i) ++classCount[static_cast<size_t>(data.labels[static_cast<size_t>(idx[static_cast<size_t>(i)])])];
    const int n = end - begin;
    long first = 0, nAll = n;
    if (comm.size() > 1) {
      // One sum gives the class counts over the processes and, in a slot per process, each
      // process's examples of the node (the others add zeros there): so how many lie before this
      // process's, without gathering every process's class counts (C + N values, not C x N).
      const auto N = static_cast<size_t>(comm.size());
      std::vector<std::int64_t> sums(Cs + N, 0);
      std::copy(classCount.begin(), classCount.end(), sums.begin());
      sums[Cs + static_cast<size_t>(comm.rank())] = n;
      comm.allreduceSum(sums.data(), sums.size());
      std::copy(sums.begin(), sums.begin() + static_cast<std::ptrdiff_t>(Cs), classCount.begin());
      nAll = 0;
      for (size_t r = 0; r < N; ++r) {
        nAll += sums[Cs + r];
        if (static_cast<int>(r) < comm.rank()) first += sums[Cs + r];
      }
    }
    std::vector<double> hist(Cs, 0.0);
    double total = 0;
    for (size_t c = 0; c < Cs; ++c) {
      hist[c] = weightSums[c][static_cast<size_t>(classCount[c])];
      total += hist[c];
    }
    const bool pure = std::count_if(hist.begin(), hist.end(), [](double v) { return v > 0; }) <= 1;
    if (depth >= s.maxDepth || pure || nAll < 2 * s.minSamplesLeaf) return makeLeaf(hist, total, nAll);

    // idx[begin, end) is in storage order (sorted at the root, kept by the stable partition
    // below), so the reads of each feature row run forwards through memory.
    const double parentEntropy = entropy(hist, total);
    std::vector<int> candidates(static_cast<size_t>(cols));
    std::iota(candidates.begin(), candidates.end(), 0);
    const int tries = std::min(s.candidateFeatures, cols);
    for (int k = 0; k < tries; ++k)  // partial Fisher-Yates: the first `tries` are a random subset
      std::swap(candidates[static_cast<size_t>(k)], candidates[static_cast<size_t>(k + std::uniform_int_distribution<int>(0, cols - 1 - k)(rng))]);

    // The classes present at this node, in class order: the histograms below have cells only
    // for them (a deep node holds two or three classes); absent classes only ever added zeros.
    std::vector<int> slot(Cs, -1);
    std::vector<double> nodeHist, weight;
    std::vector<const double*> sumOf;
    for (size_t c = 0; c < Cs; ++c)
      if (hist[c] > 0) {
        slot[c] = static_cast<int>(nodeHist.size());
        nodeHist.push_back(hist[c]);
        sumOf.push_back(weightSums[c].data());
        weight.push_back(classWeight[c]);
      }
    const size_t Cn = nodeHist.size();
    // Per-node labels (as slots) in visiting order, read once for all candidates.
    std::vector<int> label(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
      label[static_cast<size_t>(i)] = slot[static_cast<size_t>(data.labels[static_cast<size_t>(idx[static_cast<size_t>(begin + i)])])];

    double bestGain = 1e-12;
    int bestFeature = -1;
    float bestThreshold = 0;
    // How this process reads its examples (the counts are the same either way).
    const bool byExample =
        n == 0 || histogramsByExample(tries, cols, n / static_cast<double>(idx[static_cast<size_t>(end - 1)] - idx[static_cast<size_t>(begin)] + 1));
    const NodeExamples node{begin,         n,           first,           nAll, candidates.data(), tries, label.data(), weight.data(),
                            nodeHist.data(), sumOf.data(), Cn, total, parentEntropy};
    const bool scored = s.thresholdSearch == ThresholdSearch::Histogram ? histogramSearch(node, byExample, bestGain, bestFeature, bestThreshold)
                                                                         : randomSearch(node, byExample, bestGain, bestFeature, bestThreshold);
    shareBest(scored, bestGain, bestFeature, bestThreshold);
    if (bestFeature < 0) return makeLeaf(hist, total, nAll);

    // The split's examples, read the way the histograms were (rows or the column).
    const float* col = byExample || n == 0 ? nullptr : columns.get().ptr<float>(bestFeature);
    const auto goesLeft = [&](int row) { return (col ? col[row] : data.features.ptr<float>(row)[bestFeature]) < bestThreshold; };
    const auto mid = std::stable_partition(idx.begin() + begin, idx.begin() + end, goesLeft);
    split = static_cast<int>(mid - idx.begin());
    tree.nodes.push_back(Node{bestFeature, bestThreshold, -1, -1, -1, static_cast<float>(bestGain), static_cast<int>(nAll)});
    return static_cast<int>(tree.nodes.size() - 1);
  }

  /// Depth-first: the left subtree is finished before the right one starts.
  int growDepthFirst(int begin, int end, int depth) {
    int split = -1;
    const int self = makeNode(begin, end, depth, split);
    if (split < 0) return self;
    const int left = growDepthFirst(begin, split, depth + 1);
    const int right = growDepthFirst(split, end, depth + 1);
    tree.nodes[static_cast<size_t>(self)].left = left;
    tree.nodes[static_cast<size_t>(self)].right = right;
    return self;
  }

  struct Pending { int begin, end, depth, parent; bool left; };
  /// Breadth-first: every node of one depth before any of the next.
  void growBreadthFirst(int begin, int end) {
    std::vector<Pending> queue{{begin, end, 0, -1, false}};
    for (size_t q = 0; q < queue.size(); ++q) {
      const Pending p = queue[q];
      int split = -1;
      const int self = makeNode(p.begin, p.end, p.depth, split);
      if (p.parent >= 0) (p.left ? tree.nodes[static_cast<size_t>(p.parent)].left : tree.nodes[static_cast<size_t>(p.parent)].right) = self;
      if (split >= 0) {
        queue.push_back({p.begin, split, p.depth + 1, self, true});
        queue.push_back({split, p.end, p.depth + 1, self, false});
      }
    }
  }

  // Breadth-first a level at a time, each node a task of a CollectiveBatch (several processes):
  // the same tree as growBreadthFirst, with three messages a level instead of three a node.
  std::vector<Pending> level;              ///< the nodes of the next level
  std::vector<std::pair<int, int>> made;   ///< per node of `level`: its index and split (makeNode's)
  size_t levelNodes = 0, levelLeaves = 0;  ///< tree.nodes and tree.leaves before the level
  void levelTasks(std::vector<std::function<void()>>& tasks) {
    made.assign(level.size(), {-1, -1});
    levelNodes = tree.nodes.size();
    levelLeaves = tree.leaves.size();
    for (size_t i = 0; i < level.size(); ++i)
      tasks.push_back([this, i] { made[i].first = makeNode(level[i].begin, level[i].end, level[i].depth, made[i].second); });
  }
  /// After the level's tasks: its nodes and leaves in the order growBreadthFirst makes them
  /// (the batch made the leaves first: one collective, a split three), the next level queued.
  void endLevel() {
    std::vector<Node> nodes;
    std::vector<std::vector<float>> leaves;
    for (const auto& [self, split] : made) {
      Node n = tree.nodes[static_cast<size_t>(self)];
      if (n.leaf >= 0) {
        leaves.push_back(std::move(tree.leaves[static_cast<size_t>(n.leaf)]));
        n.leaf = static_cast<int>(levelLeaves + leaves.size() - 1);
      }
      nodes.push_back(n);
    }
    tree.nodes.resize(levelNodes);
    tree.leaves.resize(levelLeaves);
    tree.nodes.insert(tree.nodes.end(), nodes.begin(), nodes.end());
    for (auto& l : leaves) tree.leaves.push_back(std::move(l));
    std::vector<Pending> next;
    for (size_t i = 0; i < level.size(); ++i) {
      const Pending& p = level[i];
      const int self = static_cast<int>(levelNodes + i), split = made[i].second;
      if (p.parent >= 0) (p.left ? tree.nodes[static_cast<size_t>(p.parent)].left : tree.nodes[static_cast<size_t>(p.parent)].right) = self;
      if (split >= 0) {
        next.push_back({p.begin, split, p.depth + 1, self, true});
        next.push_back({split, p.end, p.depth + 1, self, false});
      }
    }
    level = std::move(next);
  }
};

}  // namespace

void ForestSettings::validate() const {
  if (trees < 1 || trees > 1000) throw InvalidArgumentError("trees must be 1..1000, not " + std::to_string(trees));
  if (maxDepth < 1 || maxDepth > 64) throw InvalidArgumentError("maximum depth must be 1..64, not " + std::to_string(maxDepth));
  if (!(sampleFraction > 0) || sampleFraction > 1)
    throw InvalidArgumentError("the sample fraction must be in (0, 1], not " + std::to_string(sampleFraction));
  if (candidateFeatures < 1) throw InvalidArgumentError("at least one candidate feature per node is needed");
  if (thresholds < 1) throw InvalidArgumentError("at least one threshold per candidate is needed");
  if (minSamplesLeaf < 1) throw InvalidArgumentError("minimum samples per leaf must be at least 1");
  if (thresholdSearch != ThresholdSearch::Random && thresholdSearch != ThresholdSearch::Histogram)
    throw InvalidArgumentError("the threshold search must be random or histogram");
  if (histogramBins < 2 || histogramBins > 256)
    throw InvalidArgumentError("histogram bins must be 2..256, not " + std::to_string(histogramBins));
}

const char* thresholdSearchName(ThresholdSearch search) { return search == ThresholdSearch::Histogram ? "histogram" : "random"; }

ThresholdSearch thresholdSearchFromName(const std::string& name) {
  if (name == "random") return ThresholdSearch::Random;
  if (name == "histogram") return ThresholdSearch::Histogram;
  throw InvalidArgumentError("unknown threshold search '" + name + "' (random, histogram)");
}

void TabularData::validate() const {
  if (features.empty() || features.type() != CV_32FC1)
    throw InvalidArgumentError("training features must be a non-empty CV_32FC1 matrix (one row per example)");
  if (static_cast<int>(labels.size()) != features.rows)
    throw InvalidArgumentError(std::to_string(labels.size()) + " labels for " + std::to_string(features.rows) + " examples");
  if (classes < 2) throw InvalidArgumentError("training needs at least two classes");
  std::vector<int> count(static_cast<size_t>(classes), 0);
  for (int l : labels) {
    if (l < 0 || l >= classes) throw InvalidArgumentError("label " + std::to_string(l) + " is outside 0.." + std::to_string(classes - 1));
    ++count[static_cast<size_t>(l)];
  }
  for (int c = 0; c < classes; ++c)
    if (count[static_cast<size_t>(c)] == 0) throw InvalidArgumentError("class " + std::to_string(c) + " has no examples");
}

namespace {

/// Each example's weight by class (1 / its class's frequency if balanced) from the class counts
/// of all processes.
std::vector<double> classWeights(const std::vector<std::int64_t>& count, long rows, const ForestSettings& s) {
  std::vector<double> weight(count.size(), 1.0);
  if (s.balanceClasses)
    for (size_t c = 0; c < weight.size(); ++c)
      weight[c] = static_cast<double>(rows) / (static_cast<double>(count.size()) * static_cast<double>(count[c]));
  return weight;
}

/// Grows the forest's trees on `data`, this process's rows: global rows [offset, offset + rows)
/// of `rowsAll` on all processes of `comm`. The tree's draw of rows and every node's draws come
/// from a generator seeded with (seed, tree) whose sequence depends on global sizes only, so every
/// process grows the same trees, the ones a single process grows on all rows. One process: trees
/// in parallel; more: one after the other (the collectives of a tree go in one order).
std::vector<Tree> growTrees(const TabularData& data, int cols, const ForestSettings& s, const std::vector<double>& weight,
                            const std::vector<std::int64_t>& classCount, const JobControl& job, distributed::Communicator& comm,
                            long offset, long rowsAll, std::vector<std::vector<char>>& inBag, const TreeGroups& groups = {}) {
  std::vector<Tree> trees(static_cast<size_t>(s.trees));
  // 8 bytes per row of all processes: a class's cells never hold more examples than it has.
  std::vector<std::vector<double>> weightSums(weight.size());
  for (size_t c = 0; c < weight.size(); ++c) {
    auto& sums = weightSums[c];
    sums.resize(static_cast<size_t>(classCount[c]) + 1);
    sums[0] = 0;
    for (size_t k = 1; k < sums.size(); ++k) sums[k] = sums[k - 1] + weight[c];
  }
  // The roots' examples are a sampleFraction of all rows, spread over all of them.
  const int rootTries = std::min(s.candidateFeatures, cols);
  LazyColumns columns(data.features, data.features.rows > 0 && !histogramsByExample(rootTries, cols, s.sampleFraction));
  std::atomic<long> done{0};
  inBag.assign(static_cast<size_t>(s.trees), {});
  // More processes: the trees' (depth first) or the levels' (breadth first) collectives go
  // together, one message for all of them (collective_batch.h).
  distributed::CollectiveBatch batch(comm);
  distributed::Communicator& treeComm = comm.size() > 1 ? static_cast<distributed::Communicator&>(batch) : comm;
  const auto start = [&](int t) {
    // One generator per tree, seeded from (seed, tree): the forest does not depend on which
    // thread grew which tree, so training is reproducible bit for bit.
    std::seed_seq seq{static_cast<std::uint32_t>(s.seed), static_cast<std::uint32_t>(s.seed >> 32), static_cast<std::uint32_t>(t)};
    auto made = std::make_unique<Builder>(Builder{data, columns, s, weight, weightSums, job, treeComm, cols, std::mt19937_64(seq), {}, {}, {}, {}, 0, 0});
    Builder& b = *made;
    const int n = static_cast<int>(rowsAll), local = data.features.rows;
    std::vector<int> all(static_cast<size_t>(n));
    std::iota(all.begin(), all.end(), 0);
    const int take = std::max(1, static_cast<int>(std::lround(s.sampleFraction * n)));
    for (int k = 0; k < take; ++k)
      std::swap(all[static_cast<size_t>(k)], all[static_cast<size_t>(k + std::uniform_int_distribution<int>(0, n - 1 - k)(b.rng))]);
    for (int k = 0; k < take; ++k) {  // this process's rows of the draw
      const long i = all[static_cast<size_t>(k)] - offset;
      if (i >= 0 && i < local) b.idx.push_back(static_cast<int>(i));
    }
    std::sort(b.idx.begin(), b.idx.end());
    auto& bag = inBag[static_cast<size_t>(t)];
    bag.assign(static_cast<size_t>(local), 0);
    for (int i : b.idx) bag[static_cast<size_t>(i)] = 1;
    return made;
  };
  const auto finish = [&](int t, Builder& b) {
    trees[static_cast<size_t>(t)] = std::move(b.tree);
    const long finished = ++done;
    job.report(finished, s.trees, "trained tree " + std::to_string(finished) + " of " + std::to_string(s.trees));
  };
  const auto grow = [&](int t) {
    const auto b = start(t);
    const int mine = static_cast<int>(b->idx.size());
    if (s.growth == Growth::BreadthFirst) b->growBreadthFirst(0, mine);
    else b->growDepthFirst(0, mine, 0);
    finish(t, *b);
  };
  if (comm.size() == 1) {
    tbb::parallel_for(0, s.trees, grow);
  } else if (s.growth == Growth::DepthFirst) {
    std::vector<std::function<void()>> tasks;
    for (int t = 0; t < s.trees; ++t)
      if (groups.grows(t)) tasks.push_back([&grow, t] { grow(t); });
      else start(t);  // its draw of rows (out of bag) only: another group grows it
    batch.run(tasks);
  } else {  // every tree's nodes of one level together
    std::vector<std::unique_ptr<Builder>> builders;
    for (int t = 0; t < s.trees; ++t) {
      builders.push_back(start(t));
      if (groups.grows(t)) builders.back()->level = {{0, static_cast<int>(builders.back()->idx.size()), 0, -1, false}};
    }
    for (bool more = true; more;) {
      std::vector<std::function<void()>> tasks;
      for (auto& b : builders) b->levelTasks(tasks);
      batch.run(tasks);
      more = false;
      for (auto& b : builders) {
        b->endLevel();
        more = more || !b->level.empty();
      }
    }
    for (int t = 0; t < s.trees; ++t)
      if (groups.grows(t)) finish(t, *builders[static_cast<size_t>(t)]);
  }
  if (comm.size() > 1) comm.setLevel(-1);
  return trees;
}

/// Out-of-bag accuracy and class average over the rows of all processes (counts summed).
std::pair<double, double> outOfBag(const std::vector<Tree>& trees, int C, const TabularData& data,
                                   const std::vector<std::vector<char>>& inBag, distributed::Communicator& comm) {
  const int n = data.features.rows;
  std::vector<std::int64_t> right(static_cast<size_t>(C), 0), seen(static_cast<size_t>(C), 0);
  std::mutex merge;
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 2048), [&](const tbb::blocked_range<int>& r) {
    std::vector<long> localRight(static_cast<size_t>(C), 0), localSeen(static_cast<size_t>(C), 0);
    std::vector<float> votes(static_cast<size_t>(C));
    for (int i = r.begin(); i < r.end(); ++i) {
      std::fill(votes.begin(), votes.end(), 0.0f);
      bool any = false;
      const float* row = data.features.ptr<float>(i);
      for (size_t t = 0; t < trees.size(); ++t) {
        if (inBag[t][static_cast<size_t>(i)]) continue;
        const Tree& tree = trees[t];
        int k = 0;
        while (tree.nodes[static_cast<size_t>(k)].feature >= 0) {
          const Node& node = tree.nodes[static_cast<size_t>(k)];
          k = row[node.feature] < node.threshold ? node.left : node.right;  // NaN goes right
        }
        const auto& leaf = tree.leaves[static_cast<size_t>(tree.nodes[static_cast<size_t>(k)].leaf)];
        for (int c = 0; c < C; ++c) votes[static_cast<size_t>(c)] += leaf[static_cast<size_t>(c)];
        any = true;
      }
      if (!any) continue;
      const int label = data.labels[static_cast<size_t>(i)];
      ++localSeen[static_cast<size_t>(label)];
      localRight[static_cast<size_t>(label)] += std::max_element(votes.begin(), votes.end()) - votes.begin() == label;
    }
    std::lock_guard<std::mutex> lock(merge);
    for (int c = 0; c < C; ++c) {
      right[static_cast<size_t>(c)] += localRight[static_cast<size_t>(c)];
      seen[static_cast<size_t>(c)] += localSeen[static_cast<size_t>(c)];
    }
  });
  if (comm.size() > 1) {
    comm.allreduceSum(right.data(), right.size());
    comm.allreduceSum(seen.data(), seen.size());
  }
  long allRight = 0, allSeen = 0, classes = 0;
  double average = 0;
  for (int c = 0; c < C; ++c) {
    allRight += right[static_cast<size_t>(c)];
    allSeen += seen[static_cast<size_t>(c)];
    if (seen[static_cast<size_t>(c)]) {
      average += static_cast<double>(right[static_cast<size_t>(c)]) / static_cast<double>(seen[static_cast<size_t>(c)]);
      ++classes;
    }
  }
  return {allSeen ? static_cast<double>(allRight) / static_cast<double>(allSeen) : NAN, classes ? average / static_cast<double>(classes) : NAN};
}

std::vector<std::int64_t> classCounts(const TabularData& data) {
  std::vector<std::int64_t> count(static_cast<size_t>(data.classes), 0);
  for (int l : data.labels) ++count[static_cast<size_t>(l)];
  return count;
}

}  // namespace

RandomForest RandomForest::train(const TabularData& data, const ForestSettings& s, const JobControl& job) {
  s.validate();
  data.validate();
  RandomForest forest;
  forest.classes_ = data.classes;
  forest.features_ = data.features.cols;
  const std::vector<std::int64_t> count = classCounts(data);
  const std::vector<double> weight = classWeights(count, static_cast<long>(data.labels.size()), s);
  std::vector<std::vector<char>> inBag;
  forest.trees_ = growTrees(data, data.features.cols, s, weight, count, job, distributed::singleProcess(), 0, data.features.rows, inBag);
  forest.flatten();
  forest.computeOutOfBag(data, inBag);
  return forest;
}

ShardedForest trainSharded(const TabularData& shard, int featureCount, const ForestSettings& s, distributed::Communicator& comm,
                           const JobControl& job, const TreeGroups& groups) {
  s.validate();
  if (shard.classes < 2) throw InvalidArgumentError("training needs at least two classes");
  if (featureCount < 1) throw InvalidArgumentError("training needs at least one feature column");
  if (shard.features.rows > 0 && (shard.features.type() != CV_32FC1 || shard.features.cols != featureCount))
    throw InvalidArgumentError("training features must be a CV_32FC1 matrix of " + std::to_string(featureCount) + " columns");
  if (static_cast<int>(shard.labels.size()) != shard.features.rows)
    throw InvalidArgumentError(std::to_string(shard.labels.size()) + " labels for " + std::to_string(shard.features.rows) + " examples");
  for (int l : shard.labels)
    if (l < 0 || l >= shard.classes)
      throw InvalidArgumentError("label " + std::to_string(l) + " is outside 0.." + std::to_string(shard.classes - 1));
  std::vector<std::int64_t> count = classCounts(shard);
  comm.allreduceSum(count.data(), count.size());
  for (int c = 0; c < shard.classes; ++c)
    if (count[static_cast<size_t>(c)] == 0) throw InvalidArgumentError("class " + std::to_string(c) + " has no examples");
  const std::vector<std::int64_t> rows = comm.allgather(static_cast<std::int64_t>(shard.features.rows));
  long offset = 0, rowsAll = 0;
  for (int r = 0; r < comm.size(); ++r) {
    if (r < comm.rank()) offset += rows[static_cast<size_t>(r)];
    rowsAll += rows[static_cast<size_t>(r)];
  }
  if (rowsAll > std::numeric_limits<int>::max()) throw InvalidArgumentError("training needs fewer than 2^31 examples");
  const std::vector<double> weight = classWeights(count, rowsAll, s);
  std::vector<std::vector<char>> inBag;
  std::vector<Tree> trees = growTrees(shard, featureCount, s, weight, count, job, comm, offset, rowsAll, inBag, groups);
  if (groups.count > 1) exchangeTrees(trees, groups, comm);
  ShardedForest out;
  std::tie(out.oobAccuracy, out.oobClassAverage) = outOfBag(trees, shard.classes, shard, inBag, comm);
  out.forest = RandomForest::fromTrees(shard.classes, featureCount, std::move(trees));
  return out;
}

void RandomForest::computeOutOfBag(const TabularData& data, const std::vector<std::vector<char>>& inBag) {
  std::tie(oobAccuracy_, oobClassAverage_) = outOfBag(trees_, classes_, data, inBag, distributed::singleProcess());
}

}  // namespace tof::forest

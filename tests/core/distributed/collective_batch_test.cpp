// The forest engine over several processes without MPI (issue 25): processes simulated by threads
// of this test (ThreadWorld, a Communicator whose collectives meet at a barrier), so the normal
// build's tests cover what tofcli's --mpi runs: the single-process world, agree(), the batching of
// collectives (CollectiveBatch: order, one message a round, a failing task) and the sharded trainer
// growing, on 2 to 4 "processes", with level-wise collectives and with trees split across groups,
// the forest RandomForest::train grows on one.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/distributed/collective_batch.h"
#include "core/distributed/communicator.h"
#include "core/error/errors.h"
#include "core/forest/forest.h"
#include "core/forest/sharded_training.h"

namespace tof::distributed {
namespace {

/// N processes as N threads: each collective is a meeting of all of them.
class ThreadWorld final : public Communicator {
 public:
  struct Shared {
    explicit Shared(int n) : size(n), pointers(static_cast<size_t>(n)), strings(static_cast<size_t>(n)), colors(static_cast<size_t>(n)),
                             groups(static_cast<size_t>(n)) {}
    int size;
    std::mutex mutex;
    std::condition_variable cv;
    int arrived = 0;
    long generation = 0;
    std::vector<const void*> pointers;
    std::vector<std::string> strings;
    std::vector<int> colors;
    std::vector<std::shared_ptr<Shared>> groups;
  };
  ThreadWorld(std::shared_ptr<Shared> shared, int rank) : shared_(std::move(shared)), rank_(rank) {}

  int rank() const override { return rank_; }
  int size() const override { return shared_->size; }
  void allreduceSum(std::int64_t* data, size_t n) override { reduce(data, n); }
  void allreduceSum(double* data, size_t n) override { reduce(data, n); }
  void allgather(const std::int64_t* send, size_t n, std::int64_t* recv) override {
    shared_->pointers[static_cast<size_t>(rank_)] = send;
    meet();
    for (int r = 0; r < size(); ++r)
      std::memcpy(recv + static_cast<size_t>(r) * n, shared_->pointers[static_cast<size_t>(r)], n * sizeof(std::int64_t));
    meet();
    count(n * sizeof(std::int64_t), 0);
  }
  void broadcast(std::string& bytes, int root) override {
    if (rank_ == root) shared_->strings[static_cast<size_t>(root)] = bytes;
    meet();
    bytes = shared_->strings[static_cast<size_t>(root)];
    meet();
  }
  void barrier() override { meet(); }
  [[noreturn]] void abort(const std::string& message, int) override { throw std::logic_error("abort: " + message); }
  std::unique_ptr<Communicator> split(int color, int key) override {
    shared_->colors[static_cast<size_t>(rank_)] = color;
    meet();
    int lowest = -1, members = 0, mine = 0;
    for (int r = 0; r < size(); ++r)
      if (shared_->colors[static_cast<size_t>(r)] == color) {
        if (lowest < 0) lowest = r;
        mine += r < rank_;
        ++members;
      }
    if (rank_ == lowest) shared_->groups[static_cast<size_t>(rank_)] = std::make_shared<Shared>(members);
    meet();
    auto group = shared_->groups[static_cast<size_t>(lowest)];
    meet();
    (void)key;  // ranked as here (the callers pass their rank)
    return std::make_unique<ThreadWorld>(group, mine);
  }

 private:
  template <class T>
  void reduce(T* data, size_t n) {
    shared_->pointers[static_cast<size_t>(rank_)] = data;
    meet();
    std::vector<T> sum(n, T{});
    for (int r = 0; r < size(); ++r) {
      const T* p = static_cast<const T*>(shared_->pointers[static_cast<size_t>(r)]);
      for (size_t i = 0; i < n; ++i) sum[i] += p[i];
    }
    meet();
    std::copy(sum.begin(), sum.end(), data);
    count(n * sizeof(T), 0);
  }
  void meet() {
    std::unique_lock<std::mutex> lock(shared_->mutex);
    const long g = shared_->generation;
    if (++shared_->arrived == shared_->size) {
      shared_->arrived = 0;
      ++shared_->generation;
      shared_->cv.notify_all();
    } else {
      shared_->cv.wait(lock, [&] { return shared_->generation != g; });
    }
  }
  std::shared_ptr<Shared> shared_;
  int rank_;
};

/// Runs body(world) on `n` threads, one a process; rethrows the first failure.
void onProcesses(int n, const std::function<void(ThreadWorld&)>& body) {
  auto shared = std::make_shared<ThreadWorld::Shared>(n);
  std::vector<std::thread> threads;
  std::vector<std::exception_ptr> failed(static_cast<size_t>(n));
  for (int r = 0; r < n; ++r)
    threads.emplace_back([&, r] {
      ThreadWorld world(shared, r);
      try {
        body(world);
      } catch (...) {
        failed[static_cast<size_t>(r)] = std::current_exception();
      }
    });
  for (auto& t : threads) t.join();
  for (auto& f : failed)
    if (f) std::rethrow_exception(f);
}

TEST(Communicator, TheSingleProcessWorldIsTheIdentity) {
  Communicator& one = singleProcess();
  EXPECT_EQ(one.rank(), 0);
  EXPECT_EQ(one.size(), 1);
  std::int64_t v[2] = {3, -4};
  one.allreduceSum(v, 2);
  EXPECT_EQ(v[0], 3);
  EXPECT_EQ(v[1], -4);
  EXPECT_EQ(one.allgather(7), std::vector<std::int64_t>{7});
  std::string s = "bytes";
  one.broadcast(s, 0);
  EXPECT_EQ(s, "bytes");
  const auto part = one.split(5, 0);
  EXPECT_EQ(part->size(), 1);
  EXPECT_EQ(part->rank(), 0);
  // agree() with one process rethrows the failure as it is.
  EXPECT_THROW(agree(one, std::make_exception_ptr(InvalidArgumentError("bad frame"))), InvalidArgumentError);
  EXPECT_NO_THROW(agree(one, nullptr));
}

TEST(Communicator, AgreeRaisesTheLowestFailureOnEveryProcess) {
  std::vector<std::string> messages(3);
  onProcesses(3, [&](ThreadWorld& w) {
    std::exception_ptr mine;
    if (w.rank() >= 1) mine = std::make_exception_ptr(InvalidArgumentError("cannot read frame " + std::to_string(w.rank())));
    try {
      agree(w, mine);
    } catch (const SharedFailure& e) {
      EXPECT_EQ(e.failedRank(), 1);
      messages[static_cast<size_t>(w.rank())] = e.what();
    }
  });
  for (const auto& m : messages) EXPECT_EQ(m, "process 1 of 3: cannot read frame 1 (and 1 more process failed)");
}

TEST(CollectiveBatch, TasksRunInTaskOrderAndEveryRoundIsOneMessage) {
  // Three tasks with 1, 3 and 2 collectives: 3 messages, not 6; between its collectives a task
  // appends to a log, which must read as the round-robin order on both processes.
  onProcesses(2, [](ThreadWorld& w) {
    CollectiveBatch batch(w);
    std::vector<std::string> log;
    std::vector<std::int64_t> got(3, 0);
    const int rounds[3] = {1, 3, 2};
    std::vector<std::function<void()>> tasks;
    for (int t = 0; t < 3; ++t)
      tasks.push_back([&, t] {
        for (int k = 0; k < rounds[t]; ++k) {
          log.push_back(std::to_string(t) + ":" + std::to_string(k));
          std::int64_t v[2] = {10 * t + k + w.rank(), 1};
          batch.allreduceSum(v, 2);
          EXPECT_EQ(v[0], 2 * (10 * t + k) + 1);  // rank 0's + rank 1's
          EXPECT_EQ(v[1], 2);
          got[static_cast<size_t>(t)] += v[0];
        }
        std::vector<std::int64_t> all(2);
        const std::int64_t mine = 100 + w.rank();
        if (t == 2) {  // an allgather in a task: every process's value in rank order
          batch.allgather(&mine, 1, all.data());
          EXPECT_EQ(all, (std::vector<std::int64_t>{100, 101}));
        }
      });
    batch.run(tasks);
    EXPECT_EQ(log, (std::vector<std::string>{"0:0", "1:0", "2:0", "1:1", "2:1", "1:2"}));
    EXPECT_EQ(batch.messages(), 3);  // three rounds; task 2's allgather goes with task 1's last allreduce
    EXPECT_EQ(batch.requests(), 7);
    EXPECT_EQ(w.traffic().calls, 3);  // what went through the world
  });
}

TEST(CollectiveBatch, AFailingTaskStopsTheOthersAndItsErrorReachesTheCaller) {
  onProcesses(2, [](ThreadWorld& w) {
    CollectiveBatch batch(w);
    std::atomic<int> after{0};
    std::vector<std::function<void()>> tasks;
    for (int t = 0; t < 4; ++t)
      tasks.push_back([&, t] {
        std::int64_t v = 1;
        batch.allreduceSum(&v, 1);
        if (t == 1) throw InvalidArgumentError("task 1 ran out of memory");
        batch.allreduceSum(&v, 1);
        ++after;  // never: the failure stops them at this collective
      });
    try {
      batch.run(tasks);
      ADD_FAILURE() << "run() returned";
    } catch (const InvalidArgumentError& e) {
      EXPECT_STREQ(e.what(), "task 1 ran out of memory");
    }
    EXPECT_EQ(after, 0);
  });
}

}  // namespace
}  // namespace tof::distributed

namespace tof::forest {
namespace {

using distributed::ThreadWorld;
using distributed::onProcesses;

/// Four classes of clusters in 12 columns (some uninformative, a few NaN), rare class 3.
TabularData clusters(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0, 1);
  TabularData d;
  d.classes = 4;
  d.features.create(n, 12, CV_32FC1);
  for (int i = 0; i < n; ++i) {
    const int c = i % 11 == 0 ? 3 : i % 3;
    for (int k = 0; k < 12; ++k) d.features.at<float>(i, k) = g(rng) + (k < 4 ? static_cast<float>(c == k) * 1.5f : 0.0f);
    if (i % 37 == 5) d.features.at<float>(i, 2) = NAN;
    d.labels.push_back(c);
  }
  return d;
}

/// Rows [a, b) of `d`.
TabularData rows(const TabularData& d, int a, int b) {
  TabularData part;
  part.classes = d.classes;
  if (b > a) part.features = d.features.rowRange(a, b).clone();
  part.labels.assign(d.labels.begin() + a, d.labels.begin() + b);
  return part;
}

bool sameTrees(const RandomForest& a, const RandomForest& b) {
  if (a.trees().size() != b.trees().size()) return false;
  for (size_t t = 0; t < a.trees().size(); ++t) {
    const Tree &x = a.trees()[t], &y = b.trees()[t];
    if (x.nodes.size() != y.nodes.size() || x.leaves != y.leaves || x.depth != y.depth) return false;
    if (std::memcmp(x.nodes.data(), y.nodes.data(), x.nodes.size() * sizeof(Node)) != 0) return false;
  }
  return true;
}

/// trainSharded on `processes` threads in `groups` groups (contiguous rows per process of a
/// group) against RandomForest::train on all rows: the same trees, bit for bit, on every process.
void expectSameForest(const TabularData& all, const ForestSettings& s, int processes, int groups) {
  const RandomForest one = RandomForest::train(all, s);
  const int n = all.features.rows;
  std::vector<int> same(static_cast<size_t>(processes), 0);
  std::vector<double> oob(static_cast<size_t>(processes), 0);
  onProcesses(processes, [&](ThreadWorld& w) {
    const int g = w.rank() * groups / w.size();
    std::unique_ptr<distributed::Communicator> split = groups > 1 ? w.split(g, w.rank()) : nullptr;
    distributed::Communicator& group = split ? *split : w;
    const int r = group.rank(), p = group.size();
    const ShardedForest f = trainSharded(rows(all, n * r / p, n * (r + 1) / p), all.features.cols, s, group, {}, TreeGroups{&w, g, groups});
    same[static_cast<size_t>(w.rank())] = sameTrees(f.forest, one);
    oob[static_cast<size_t>(w.rank())] = f.oobAccuracy;
  });
  for (int r = 0; r < processes; ++r) {
    EXPECT_TRUE(same[static_cast<size_t>(r)]) << "process " << r << " of " << processes << ", " << groups << " group(s)";
    EXPECT_EQ(oob[static_cast<size_t>(r)], one.oobAccuracy()) << "process " << r;
  }
}

TEST(ShardedTraining, ProcessesGrowTheSingleProcessForestDepthFirstTreesBatched) {
  ForestSettings s;
  s.trees = 4;
  s.maxDepth = 8;
  s.candidateFeatures = 5;
  s.balanceClasses = true;
  expectSameForest(clusters(1500, 3), s, 2, 1);
  expectSameForest(clusters(1500, 3), s, 3, 1);
}

TEST(ShardedTraining, BreadthFirstLevelsInOneMessageGiveTheSameForest) {
  ForestSettings s;
  s.trees = 3;
  s.maxDepth = 9;
  s.candidateFeatures = 6;
  s.growth = Growth::BreadthFirst;
  expectSameForest(clusters(1200, 5), s, 2, 1);
  s.thresholdSearch = ThresholdSearch::Histogram;
  s.histogramBins = 16;
  expectSameForest(clusters(1200, 5), s, 3, 1);
}

TEST(ShardedTraining, TreesSplitAcrossGroupsGiveTheSameForest) {
  ForestSettings s;
  s.trees = 5;
  s.maxDepth = 7;
  s.candidateFeatures = 4;
  expectSameForest(clusters(1000, 7), s, 4, 2);  // 2 groups of 2
  s.growth = Growth::BreadthFirst;
  expectSameForest(clusters(1000, 7), s, 3, 3);  // 3 groups of 1: each grows its trees alone
}

TEST(ShardedTraining, ReduceScatterAndPerNodeCollectivesGiveTheSameForest) {
  // Reduce-scatter: each node's counts summed and scored by one process only (the others skip
  // the sweep), the chosen split shared; per node: every collective its own, as before batching.
  struct Restore {
    ~Restore() { distributed::setBatchMode({}); }
  } restore;
  ForestSettings s;
  s.trees = 3;
  s.maxDepth = 8;
  s.candidateFeatures = 5;
  s.balanceClasses = true;
  for (const distributed::BatchMode mode : {distributed::BatchMode{true, true}, distributed::BatchMode{false, false}}) {
    distributed::setBatchMode(mode);
    s.growth = Growth::BreadthFirst;
    expectSameForest(clusters(1200, 11), s, 3, 1);
    s.growth = Growth::DepthFirst;
    s.thresholdSearch = ThresholdSearch::Histogram;
    expectSameForest(clusters(1200, 11), s, 2, 1);
    s.thresholdSearch = ThresholdSearch::Random;
  }
}

}  // namespace
}  // namespace tof::forest

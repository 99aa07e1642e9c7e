#pragma once
// The processes that train or predict together (issue 25): the few collective operations the
// forest engine and tofcli need, behind one small interface. singleProcess() is the world of one
// process that the rest of the code uses when MPI is not in play (every collective is the
// identity); the MPI implementation lives in the separate library tof_mpi
// (core/distributed/mpi_communicator.h), built only when CMake finds MPI, so tof_core builds and
// runs without it.
//
// Collectives must be called by every process in the same order with the same counts. Integer
// reductions are exact whatever the order of the processes, which is what makes a forest trained
// on N processes bit-identical to one trained on one.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "core/error/errors.h"

namespace tof::distributed {

/// What went through the collectives since construction (or resetTraffic): calls, and the bytes
/// each process contributed (its send buffers).
struct Traffic {
  long calls = 0;
  long long bytes = 0;
  double seconds = 0;  ///< inside collectives (transfer and waiting for the other processes)
  double cpuSeconds = 0;  ///< this process's CPU time inside them (MPI polls while it waits)
  /// By the tree level a forest's node was at (Communicator::setLevel), the same figures.
  std::vector<long> callsByLevel;
  std::vector<long long> bytesByLevel;
};

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// In place: data[i] becomes the sum over processes of their data[i].
  virtual void allreduceSum(std::int64_t* data, size_t count) = 0;
  /// In place: the sum over processes (rounding depends on the reduction order: for figures that
  /// do not reach a model file, such as timings).
  virtual void allreduceSum(double* data, size_t count) = 0;
  /// recv (size() x count) holds every process's `send`, in rank order.
  virtual void allgather(const std::int64_t* send, size_t count, std::int64_t* recv) = 0;
  /// `bytes` of process `root` on every process.
  virtual void broadcast(std::string& bytes, int root) = 0;
  virtual void barrier() = 0;
  /// Prints `message` to stderr and ends every process with `code` (MPI_Abort): for a failure
  /// that the other processes cannot learn of because they wait in a collective.
  [[noreturn]] virtual void abort(const std::string& message, int code) = 0;
  /// The processes of this world that pass the same `color`, ranked by `key` (ties: by their
  /// rank here), as a world of their own (MPI_Comm_split): for trees grown by groups of
  /// processes. Collective.
  virtual std::unique_ptr<Communicator> split(int color, int key) = 0;

  const Traffic& traffic() const { return traffic_; }
  void resetTraffic() { traffic_ = {}; }
  /// For a sum that one process needs whole (it then shares what it made of it, shareFromOwner):
  /// the sum of data[i] over the processes, at least on the process this returns true on, which
  /// is the same one for every process (here: an allreduce, every process owns it).
  /// CollectiveBatch in reduce-scatter mode gives each process the sums of a share of a round's
  /// requests only.
  virtual bool reduceToOwner(std::int64_t* data, size_t count) {
    allreduceSum(data, count);
    return true;
  }
  /// Whether reduceToOwner leaves some processes without the sums (then the owners must share).
  virtual bool ownersOnly() const { return false; }
  /// The owner's data[0..count) on every process (an allreduce with zeros from the others).
  void shareFromOwner(std::int64_t* data, size_t count, bool owner) {
    if (!owner)
      for (size_t i = 0; i < count; ++i) data[i] = 0;
    allreduceSum(data, count);
  }
  /// A reduce-scatter: data (sum of counts long) summed over the processes, of which this
  /// process receives slice rank() (counts[rank()] values at the sum of the counts before it);
  /// the rest of data is left as it was or summed. Here: an allreduce.
  virtual void reduceScatterSum(std::int64_t* data, const std::vector<size_t>& counts) {
    size_t n = 0;
    for (size_t c : counts) n += c;
    allreduceSum(data, n);
  }
  /// Counts the collectives that follow under tree level `level` as well (-1: none).
  virtual void setLevel(int level) { level_ = level; }
  /// Adds to the figures of tree level `level` without a collective (a message that carried
  /// several levels' requests: CollectiveBatch).
  void countLevel(int level, long calls, long long bytes) {
    const int saved = level_;
    level_ = level;
    addToLevel(calls, bytes);
    level_ = saved;
  }

  // Conveniences over the primitives.
  std::int64_t sum(std::int64_t v) {
    allreduceSum(&v, 1);
    return v;
  }
  std::vector<std::int64_t> allgather(std::int64_t v) {
    std::vector<std::int64_t> all(static_cast<size_t>(size()));
    allgather(&v, 1, all.data());
    return all;
  }

 protected:
  void count(size_t bytes, double seconds, double cpuSeconds = 0) {
    ++traffic_.calls;
    traffic_.bytes += static_cast<long long>(bytes);
    traffic_.seconds += seconds;
    traffic_.cpuSeconds += cpuSeconds;
    addToLevel(1, static_cast<long long>(bytes));
  }

 private:
  void addToLevel(long calls, long long bytes) {
    if (level_ < 0) return;
    const auto l = static_cast<size_t>(level_);
    if (traffic_.bytesByLevel.size() <= l) {
      traffic_.bytesByLevel.resize(l + 1, 0);
      traffic_.callsByLevel.resize(l + 1, 0);
    }
    traffic_.callsByLevel[l] += calls;
    traffic_.bytesByLevel[l] += bytes;
  }

  Traffic traffic_;
  int level_ = -1;
};

/// A failure every process of a world knows of (agree() raised it on each of them), so each
/// can end without waiting for the others: tofcli prints it once, on rank 0.
class SharedFailure : public Error {
 public:
  SharedFailure(int rank, const std::string& message) : Error(message), rank_(rank) {}
  int failedRank() const { return rank_; }  ///< the lowest process that failed

 private:
  int rank_;
};

/// A collective check after a step that may fail on some processes only (reading their frames):
/// with one process, rethrows `local` as it is; with more, if any process failed, every process
/// throws SharedFailure with the message of the lowest one that did ("process R of N: ...", or
/// the message alone when every process failed), else returns. Every process must call it.
void agree(Communicator& comm, const std::exception_ptr& local);

/// The world of this process alone: rank 0 of 1. Thread-safe (it keeps no traffic figures).
Communicator& singleProcess();

}  // namespace tof::distributed

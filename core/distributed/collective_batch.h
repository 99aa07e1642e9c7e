#pragma once
// Many collectives in one message (issue 25): tasks that each make their own sequence of
// collectives, as the nodes of a tree level or the trees of a forest do, run as if one after the
// other, but every task's next collective waits until all of them have asked, and then one
// collective of the world carries them all (PLANET's level-wise aggregation, Panda et al. 2009).
//
// The tasks run as coroutines on the thread that called run() (each on a stack of its own,
// ucontext: switching costs no trip through the scheduler, which on a loaded machine costs
// milliseconds a switch), ONE AT A TIME and in task order: task i runs until it asks for a
// collective (or ends), then task i + 1 runs, and so on; once every live task waits, run() makes
// one collective over the requests, concatenated in task order, hands each task its part and the
// turn to the first live task again. Only that thread talks to MPI. Anything a task does between two of its collectives (drawing from a generator that
// the next task uses too, appending to a tree) therefore happens in the same order on every
// process, and in the order the tasks would run one after the other whenever it only depends on
// what each task has received. The tasks need not make the same number of collectives.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/distributed/communicator.h"

namespace tof::distributed {

/// How the batches of a process go out (tofcli train --mpi-collectives; docs/scale-out.md).
struct BatchMode {
  /// false: every request is its own collective, tasks run one after the other (per node, as
  /// before 2026-12-24: for comparison).
  bool combine = true;
  /// true: a round of reduceToOwner requests is a reduce-scatter, each process owning a share of
  /// the requests (by bytes, in task order) and the others receiving nothing of them.
  bool reduceScatter = false;
};
/// The mode of CollectiveBatches made from now on (process-wide; set once, at start).
void setBatchMode(const BatchMode& mode);
BatchMode batchMode();

class CollectiveBatch final : public Communicator {
 public:
  /// Over the processes of `world` (which does the actual collectives).
  explicit CollectiveBatch(Communicator& world);
  ~CollectiveBatch() override;

  int rank() const override { return world_.rank(); }
  int size() const override { return world_.size(); }
  /// From a task: waits for the round's combined allreduce. From elsewhere: the world's.
  void allreduceSum(std::int64_t* data, size_t count) override;
  /// From a task: as an allreduce of size() x count values, zero but this process's slot.
  void allgather(const std::int64_t* send, size_t count, std::int64_t* recv) override;
  /// Outside run() only (InvalidArgumentError from a task).
  void allreduceSum(double* data, size_t count) override;
  void broadcast(std::string& bytes, int root) override;
  void barrier() override;
  [[noreturn]] void abort(const std::string& message, int code) override;
  /// Outside run() only: the world's.
  std::unique_ptr<Communicator> split(int color, int key) override;
  /// From a task, in reduce-scatter mode: waits for the round's reduce-scatter; true if this
  /// process received the sums. Otherwise the allreduce.
  bool reduceToOwner(std::int64_t* data, size_t count) override;
  bool ownersOnly() const override { return mode_.combine && mode_.reduceScatter && size() > 1; }
  /// From a task: the tree level its next collectives belong to (for the world's figures).
  void setLevel(int level) override;

  /// Runs every task to its end as described above; the world's traffic by level counts a
  /// message once for each level with a request in it, with that level's bytes. If a task
  /// throws, the others are stopped at their next collective and the first (in task order)
  /// exception is rethrown here, on every process where it happened (the others then wait in a
  /// collective: the caller must end them, as tofcli does with abort()). Not reentrant.
  void run(const std::vector<std::function<void()>>& tasks);

  /// Combined messages since construction, and requests they carried.
  long messages() const { return messages_; }
  long requests() const { return requests_; }

 private:
  struct Slot;
  struct Scheduler;
  bool inTask() const;  ///< called from a task of run()
  bool post(std::int64_t* data, size_t count, bool owned);
  static void enter();         // a task's context starts here
  void resume(size_t task);    // runs it until its next collective or its end
  void combine();
  void runAtOnce(const std::vector<std::function<void()>>& tasks);

  Communicator& world_;
  std::vector<Slot*> slots_;
  long current_ = -1;  ///< the task running; -1: run() itself
  std::thread::id runner_;
  bool stopping_ = false;
  long messages_ = 0, requests_ = 0;
  BatchMode mode_;
  std::unique_ptr<Scheduler> scheduler_;
};

}  // namespace tof::distributed

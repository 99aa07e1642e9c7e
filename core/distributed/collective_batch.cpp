#include "core/distributed/collective_batch.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <thread>

#include "core/error/errors.h"

namespace tof::distributed {
namespace {

BatchMode gMode;

thread_local const CollectiveBatch* tBatch = nullptr;  // the batch whose task this thread runs
thread_local size_t tTask = 0;

/// Thrown inside the other tasks once one has failed: ends them at their next collective.
struct Stopped {};

}  // namespace

void setBatchMode(const BatchMode& mode) { gMode = mode; }
BatchMode batchMode() { return gMode; }

struct CollectiveBatch::Slot {
  std::function<void()> fn;
  std::thread thread;
  std::condition_variable wake;
  bool done = false;
  std::int64_t* data = nullptr;  ///< the request this task waits with
  size_t count = 0;
  bool owned = false;  ///< a reduceToOwner request
  bool owner = true;   ///< its answer
  int level = -1;
  std::exception_ptr error;
};

CollectiveBatch::CollectiveBatch(Communicator& world) : world_(world), mode_(gMode) {}

CollectiveBatch::~CollectiveBatch() = default;

void CollectiveBatch::abort(const std::string& message, int code) {
  world_.abort(message, code);
  std::_Exit(code);  // the world's abort does not return
}

void CollectiveBatch::setLevel(int level) {
  if (tBatch == this) slots_[tTask]->level = level;
  else world_.setLevel(level);
}

void CollectiveBatch::allreduceSum(std::int64_t* data, size_t count) {
  if (tBatch != this || !mode_.combine) return world_.allreduceSum(data, count);
  post(data, count, false);
}

bool CollectiveBatch::reduceToOwner(std::int64_t* data, size_t count) {
  if (tBatch != this || !mode_.combine || !mode_.reduceScatter) {
    allreduceSum(data, count);
    return true;
  }
  return post(data, count, true);
}

void CollectiveBatch::allgather(const std::int64_t* send, size_t count, std::int64_t* recv) {
  if (tBatch != this || !mode_.combine) return world_.allgather(send, count, recv);
  const size_t all = count * static_cast<size_t>(size());
  std::vector<std::int64_t> buffer(all, 0);
  if (count) std::memcpy(buffer.data() + count * static_cast<size_t>(rank()), send, count * sizeof(std::int64_t));
  post(buffer.data(), all, false);
  if (all) std::memcpy(recv, buffer.data(), all * sizeof(std::int64_t));
}

void CollectiveBatch::allreduceSum(double* data, size_t count) {
  if (tBatch == this) throw InvalidArgumentError("CollectiveBatch: a task's collectives must be integer ones");
  world_.allreduceSum(data, count);
}

void CollectiveBatch::broadcast(std::string& bytes, int root) {
  if (tBatch == this) throw InvalidArgumentError("CollectiveBatch: a task cannot broadcast");
  world_.broadcast(bytes, root);
}

void CollectiveBatch::barrier() {
  if (tBatch == this) throw InvalidArgumentError("CollectiveBatch: a task cannot wait at a barrier");
  world_.barrier();
}

std::unique_ptr<Communicator> CollectiveBatch::split(int color, int key) {
  if (tBatch == this) throw InvalidArgumentError("CollectiveBatch: a task cannot split the world");
  return world_.split(color, key);
}

void CollectiveBatch::passTurnFrom(size_t task) {
  for (size_t j = task + 1; j < slots_.size(); ++j)
    if (!slots_[j]->done) {
      turn_ = static_cast<long>(j);
      slots_[j]->wake.notify_one();
      return;
    }
  turn_ = -1;
  mainWakes_.notify_one();
}

bool CollectiveBatch::post(std::int64_t* data, size_t count, bool owned) {
  const size_t me = tTask;
  std::unique_lock<std::mutex> lock(mutex_);
  Slot& s = *slots_[me];
  s.data = data;
  s.count = count;
  s.owned = owned;
  s.owner = true;
  passTurnFrom(me);
  s.wake.wait(lock, [&] { return turn_ == static_cast<long>(me) || stopping_; });
  if (stopping_) throw Stopped{};
  return s.owner;
}

void CollectiveBatch::combine() {
  size_t total = 0;
  std::map<int, long long> bytesByLevel;
  long carried = 0;
  for (Slot* s : slots_)
    if (!s->done) {
      total += s->count;
      bytesByLevel[s->level] += static_cast<long long>(s->count * sizeof(std::int64_t));
      ++carried;
    }
  std::vector<std::int64_t> buffer(total);
  size_t at = 0;
  for (Slot* s : slots_)
    if (!s->done && s->count) {
      std::memcpy(buffer.data() + at, s->data, s->count * sizeof(std::int64_t));
      at += s->count;
    }
  world_.setLevel(-1);
  bool scatter = mode_.reduceScatter && size() > 1;
  for (Slot* s : slots_)
    if (!s->done) scatter = scatter && s->owned;
  // Each reduceToOwner request to one process, contiguous in task order, by the middle of its
  // bytes (also when other requests make the round an allreduce: one owner shares its result).
  const auto N = static_cast<size_t>(size());
  std::vector<size_t> counts(N, 0);
  size_t start = 0;
  for (Slot* s : slots_)
    if (!s->done) {
      const size_t owner = total ? std::min(N - 1, (start + s->count / 2) * N / total) : 0;
      counts[owner] += s->count;
      if (s->owned) s->owner = owner == static_cast<size_t>(rank());
      start += s->count;
    }
  if (scatter) {
    world_.reduceScatterSum(buffer.data(), counts);
  } else {
    world_.allreduceSum(buffer.data(), total);
  }
  for (const auto& [level, bytes] : bytesByLevel)
    if (level >= 0) world_.countLevel(level, 1, bytes);
  at = 0;
  for (Slot* s : slots_)
    if (!s->done && s->count) {
      std::memcpy(s->data, buffer.data() + at, s->count * sizeof(std::int64_t));
      at += s->count;
    }
  ++messages_;
  requests_ += carried;
}

void CollectiveBatch::run(const std::vector<std::function<void()>>& tasks) {
  if (tBatch == this || !slots_.empty()) throw InvalidArgumentError("CollectiveBatch::run is not reentrant");
  // At most kThreads at once: later tasks run after the earlier ones have ended, which keeps
  // their order (a few more messages for a level of thousands of nodes).
  if (!mode_.combine) {  // one after the other on this thread, every collective its own
    for (const auto& task : tasks) task();
    return;
  }
  constexpr size_t kThreads = 512;
  if (tasks.size() > kThreads) {
    for (size_t at = 0; at < tasks.size(); at += kThreads)
      runAtOnce({tasks.begin() + static_cast<long>(at), tasks.begin() + static_cast<long>(std::min(tasks.size(), at + kThreads))});
    return;
  }
  runAtOnce(tasks);
}

void CollectiveBatch::runAtOnce(const std::vector<std::function<void()>>& tasks) {
  std::vector<Slot> slots(tasks.size());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = false;
    turn_ = tasks.empty() ? -1 : 0;
    for (size_t i = 0; i < tasks.size(); ++i) {
      slots[i].fn = tasks[i];
      slots_.push_back(&slots[i]);
    }
  }
  for (size_t i = 0; i < slots.size(); ++i)
    slots[i].thread = std::thread([this, i] {
      tBatch = this;
      tTask = i;
      Slot& s = *slots_[i];
      {
        std::unique_lock<std::mutex> lock(mutex_);
        s.wake.wait(lock, [&] { return turn_ == static_cast<long>(i) || stopping_; });
        if (stopping_) {
          s.done = true;
          return;
        }
      }
      try {
        s.fn();
      } catch (const Stopped&) {
      } catch (...) {
        s.error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      s.done = true;
      if (s.error && !stopping_) {
        stopping_ = true;
        for (Slot* o : slots_) o->wake.notify_one();
        mainWakes_.notify_one();
      } else if (!stopping_) {
        passTurnFrom(i);
      }
    });
  {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      mainWakes_.wait(lock, [&] { return turn_ == -1 || stopping_; });
      if (stopping_) break;
      size_t first = slots_.size();
      for (size_t j = 0; j < slots_.size() && first == slots_.size(); ++j)
        if (!slots_[j]->done) first = j;
      if (first == slots_.size()) break;  // every task has ended
      lock.unlock();
      try {
        combine();
      } catch (...) {
        lock.lock();
        stopping_ = true;
        for (Slot* o : slots_) o->wake.notify_one();
        lock.unlock();
        for (Slot& s : slots) s.thread.join();
        slots_.clear();
        throw;
      }
      lock.lock();
      turn_ = static_cast<long>(first);
      slots_[first]->wake.notify_one();
    }
    if (stopping_)
      for (Slot* o : slots_) o->wake.notify_one();
  }
  for (Slot& s : slots) s.thread.join();
  slots_.clear();
  for (Slot& s : slots)
    if (s.error) std::rethrow_exception(s.error);
}

}  // namespace tof::distributed

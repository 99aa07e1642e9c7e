#include "core/distributed/collective_batch.h"

#include <sys/mman.h>
#include <ucontext.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <thread>

#include "core/error/errors.h"

// The tasks are coroutines on stacks of their own (ucontext). Under AddressSanitizer and
// ThreadSanitizer every switch is announced, so that ASan knows which stack is in use (an
// exception thrown on a task's stack is otherwise taken for a jump off the thread's stack, and
// the stack-use-after-return fake frames of one task for another's) and TSan gives each task
// its own shadow stack and orders the switches. The normal build has none of it.
#if defined(__SANITIZE_ADDRESS__)
#define TOF_ASAN_FIBERS 1
#endif
#if defined(__SANITIZE_THREAD__)
#define TOF_TSAN_FIBERS 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TOF_ASAN_FIBERS 1
#endif
#if __has_feature(thread_sanitizer)
#define TOF_TSAN_FIBERS 1
#endif
#endif
#if defined(TOF_ASAN_FIBERS)
#include <sanitizer/common_interface_defs.h>
#endif
#if defined(TOF_TSAN_FIBERS)
#include <sanitizer/tsan_interface.h>
#endif

namespace tof::distributed {
namespace {

BatchMode gMode;

thread_local CollectiveBatch* tEntering = nullptr;  // the batch whose task a new context starts

/// A task's stack: reserved, not committed (pages come as they are touched), a guard page below.
constexpr size_t kStackBytes = size_t{1} << 20;

/// Thrown inside the other tasks once one has failed: ends them at their next collective.
struct Stopped {};

/// What the sanitizers need to know of one side of a switch (nothing in the normal build).
struct FiberState {
#if defined(TOF_ASAN_FIBERS)
  void* fakeStack = nullptr;     ///< ASan's fake frames of this side while the other runs
  const void* bottom = nullptr;  ///< the stack this side runs on (the thread's, for the scheduler)
  size_t size = 0;
#endif
#if defined(TOF_TSAN_FIBERS)
  void* tsan = nullptr;  ///< TSan's context of this side
#endif
};

// Both are inlined into the function that switches: TSan keeps a shadow stack of the calls of
// each context, and a function of its own would enter on one context and return on the other.

/// Called just before swapcontext from `from` to `to`. `leaving`: `from` ends with this switch
/// (a task that returned).
__attribute__((always_inline)) inline void beforeSwitch([[maybe_unused]] FiberState& from, [[maybe_unused]] FiberState& to, [[maybe_unused]] bool leaving) {
#if defined(TOF_TSAN_FIBERS)
  __tsan_switch_to_fiber(to.tsan, 0);  // 0: the switch orders what both sides did
#endif
#if defined(TOF_ASAN_FIBERS)
  __sanitizer_start_switch_fiber(leaving ? nullptr : &from.fakeStack, to.bottom, to.size);
#endif
}

/// Called first thing after a switch to `self` (`other`: the side it came from, whose stack
/// ASan reports: the scheduler's is learnt this way).
__attribute__((always_inline)) inline void afterSwitch([[maybe_unused]] FiberState& self, [[maybe_unused]] FiberState& other) {
#if defined(TOF_ASAN_FIBERS)
  __sanitizer_finish_switch_fiber(self.fakeStack, &other.bottom, &other.size);
#endif
}

}  // namespace

void setBatchMode(const BatchMode& mode) { gMode = mode; }
BatchMode batchMode() { return gMode; }

struct CollectiveBatch::Slot {
  std::function<void()> fn;
  ucontext_t context{};
  void* stack = nullptr;
  bool started = false, done = false;
  std::int64_t* data = nullptr;  ///< the request this task waits with
  size_t count = 0;
  bool owned = false;  ///< a reduceToOwner request
  bool owner = true;   ///< its answer
  int level = -1;
  std::exception_ptr error;
  FiberState fiber;
  Slot() = default;
  Slot(const Slot&) = delete;
  Slot& operator=(const Slot&) = delete;
  ~Slot() {
#if defined(TOF_TSAN_FIBERS)
    if (fiber.tsan) __tsan_destroy_fiber(fiber.tsan);
#endif
    if (stack) munmap(stack, kStackBytes);
  }
};

struct CollectiveBatch::Scheduler {
  ucontext_t context{};  ///< where run() waits while a task runs
  FiberState fiber;      ///< the thread that called run()
};

CollectiveBatch::CollectiveBatch(Communicator& world) : world_(world), mode_(gMode), scheduler_(std::make_unique<Scheduler>()) {}

CollectiveBatch::~CollectiveBatch() = default;

bool CollectiveBatch::inTask() const { return current_ >= 0 && std::this_thread::get_id() == runner_; }

void CollectiveBatch::abort(const std::string& message, int code) {
  world_.abort(message, code);
  std::_Exit(code);  // the world's abort does not return
}

void CollectiveBatch::setLevel(int level) {
  if (inTask()) slots_[static_cast<size_t>(current_)]->level = level;
  else world_.setLevel(level);
}

void CollectiveBatch::allreduceSum(std::int64_t* data, size_t count) {
  if (!inTask() || !mode_.combine) return world_.allreduceSum(data, count);
  post(data, count, false);
}

bool CollectiveBatch::reduceToOwner(std::int64_t* data, size_t count) {
  if (!inTask() || !mode_.combine || !mode_.reduceScatter) {
    allreduceSum(data, count);
    return true;
  }
  return post(data, count, true);
}

void CollectiveBatch::allgather(const std::int64_t* send, size_t count, std::int64_t* recv) {
  if (!inTask() || !mode_.combine) return world_.allgather(send, count, recv);
  const size_t all = count * static_cast<size_t>(size());
  std::vector<std::int64_t> buffer(all, 0);
  if (count) std::memcpy(buffer.data() + count * static_cast<size_t>(rank()), send, count * sizeof(std::int64_t));
  post(buffer.data(), all, false);
  if (all) std::memcpy(recv, buffer.data(), all * sizeof(std::int64_t));
}

void CollectiveBatch::allreduceSum(double* data, size_t count) {
  if (inTask()) throw InvalidArgumentError("CollectiveBatch: a task's collectives must be integer ones");
  world_.allreduceSum(data, count);
}

void CollectiveBatch::broadcast(std::string& bytes, int root) {
  if (inTask()) throw InvalidArgumentError("CollectiveBatch: a task cannot broadcast");
  world_.broadcast(bytes, root);
}

void CollectiveBatch::barrier() {
  if (inTask()) throw InvalidArgumentError("CollectiveBatch: a task cannot wait at a barrier");
  world_.barrier();
}

std::unique_ptr<Communicator> CollectiveBatch::split(int color, int key) {
  if (inTask()) throw InvalidArgumentError("CollectiveBatch: a task cannot split the world");
  return world_.split(color, key);
}

bool CollectiveBatch::post(std::int64_t* data, size_t count, bool owned) {
  Slot& s = *slots_[static_cast<size_t>(current_)];
  s.data = data;
  s.count = count;
  s.owned = owned;
  s.owner = true;
  FiberState& scheduler = scheduler_->fiber;
  beforeSwitch(s.fiber, scheduler, false);
  swapcontext(&s.context, &scheduler_->context);  // back when the round's collective is done
  afterSwitch(s.fiber, scheduler);
  if (stopping_) throw Stopped{};
  return s.owner;
}

void CollectiveBatch::enter() {
  CollectiveBatch* self = tEntering;
  Slot& s = *self->slots_[static_cast<size_t>(self->current_)];
  FiberState& scheduler = self->scheduler_->fiber;
  afterSwitch(s.fiber, scheduler);  // the first switch to this task (no fake frames yet)
  try {
    s.fn();
  } catch (const Stopped&) {
  } catch (...) {
    s.error = std::current_exception();
  }
  s.done = true;
  // Back to the scheduler, never to return here. Not by returning (uc_link): under TSan the
  // return from this function would then be taken from the scheduler's shadow stack.
  beforeSwitch(s.fiber, scheduler, true);
  setcontext(&self->scheduler_->context);
}

void CollectiveBatch::resume(size_t task) {
  Slot& s = *slots_[task];
  if (!s.started) {
    s.stack = mmap(nullptr, kStackBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE | MAP_STACK, -1, 0);
    if (s.stack == MAP_FAILED) {
      s.stack = nullptr;
      throw std::bad_alloc();
    }
    mprotect(s.stack, 4096, PROT_NONE);  // an overflow faults instead of writing below the stack
    getcontext(&s.context);
    s.context.uc_stack.ss_sp = s.stack;
    s.context.uc_stack.ss_size = kStackBytes;
    s.context.uc_link = &scheduler_->context;
    makecontext(&s.context, &CollectiveBatch::enter, 0);
#if defined(TOF_ASAN_FIBERS)
    s.fiber.bottom = s.stack;
    s.fiber.size = kStackBytes;
#endif
#if defined(TOF_TSAN_FIBERS)
    s.fiber.tsan = __tsan_create_fiber(0);
#endif
    s.started = true;
  }
  current_ = static_cast<long>(task);
  tEntering = this;
#if defined(TOF_TSAN_FIBERS)
  scheduler_->fiber.tsan = __tsan_get_current_fiber();  // the thread that runs the batch
#endif
  beforeSwitch(scheduler_->fiber, s.fiber, false);
  swapcontext(&scheduler_->context, &s.context);  // until its next collective or its end
  afterSwitch(scheduler_->fiber, s.fiber);
  current_ = -1;
#if defined(TOF_TSAN_FIBERS)
  if (s.done && s.fiber.tsan) {  // it has returned: its context is not needed again
    __tsan_destroy_fiber(s.fiber.tsan);
    s.fiber.tsan = nullptr;
  }
#endif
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
  if (inTask() || !slots_.empty()) throw InvalidArgumentError("CollectiveBatch::run is not reentrant");
  // At most kTasks at once (a stack each, 1 MB reserved): later tasks run after the earlier
  // ones have ended, which keeps their order (a few more messages for a level that large).
  if (!mode_.combine) {  // one after the other on this thread, every collective its own
    for (const auto& task : tasks) task();
    return;
  }
  constexpr size_t kTasks = 4096;
  if (tasks.size() > kTasks) {
    for (size_t at = 0; at < tasks.size(); at += kTasks)
      runAtOnce({tasks.begin() + static_cast<long>(at), tasks.begin() + static_cast<long>(std::min(tasks.size(), at + kTasks))});
    return;
  }
  runAtOnce(tasks);
}

void CollectiveBatch::runAtOnce(const std::vector<std::function<void()>>& tasks) {
  std::vector<std::unique_ptr<Slot>> slots;
  for (const auto& task : tasks) {
    slots.push_back(std::make_unique<Slot>());
    slots.back()->fn = task;
    slots_.push_back(slots.back().get());
  }
  runner_ = std::this_thread::get_id();
  stopping_ = false;
  std::exception_ptr failed;
  try {
    for (;;) {
      bool live = false;
      for (size_t i = 0; i < slots_.size() && !stopping_; ++i) {
        if (slots_[i]->done) continue;
        resume(i);
        if (slots_[i]->error) stopping_ = true;
        live = live || !slots_[i]->done;
      }
      if (stopping_ || !live) break;
      combine();
    }
  } catch (...) {  // the collective itself, or a task's stack
    failed = std::current_exception();
  }
  // Stopped: the tasks that wait in a collective unwind (their post() throws), the rest never start.
  stopping_ = true;
  for (size_t i = 0; i < slots_.size(); ++i)
    if (slots_[i]->started && !slots_[i]->done) resume(i);
  slots_.clear();
  if (failed) std::rethrow_exception(failed);
  for (const auto& s : slots)
    if (s->error) std::rethrow_exception(s->error);
}

}  // namespace tof::distributed

#include "core/distributed/mpi_communicator.h"

// MPI's C interface only (OpenMPI and MPICH otherwise pull in their deprecated C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <vector>

#include "core/error/errors.h"

namespace tof::distributed {
namespace {

/// MPI counts are int: long buffers go in slices.
constexpr size_t kSlice = static_cast<size_t>(INT_MAX) / 2;

double now() { return MPI_Wtime(); }
double cpuNow() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The processes of one MPI communicator (the world, or a group split from it).
class MpiComm : public Communicator {
 public:
  explicit MpiComm(MPI_Comm comm) : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }
  ~MpiComm() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (comm_ != MPI_COMM_WORLD && !finalized) MPI_Comm_free(&comm_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void allreduceSum(std::int64_t* data, size_t n) override {
    const double t0 = now(), c0 = cpuNow();
    for (size_t at = 0; at < n || (n == 0 && at == 0); at += kSlice) {
      const int k = static_cast<int>(std::min(kSlice, n - at));
      MPI_Allreduce(MPI_IN_PLACE, data + at, k, MPI_INT64_T, MPI_SUM, comm_);
      if (n == 0) break;
    }
    count(n * sizeof(std::int64_t), now() - t0, cpuNow() - c0);
  }
  void allreduceSum(double* data, size_t n) override {
    const double t0 = now(), c0 = cpuNow();
    for (size_t at = 0; at < n || (n == 0 && at == 0); at += kSlice) {
      const int k = static_cast<int>(std::min(kSlice, n - at));
      MPI_Allreduce(MPI_IN_PLACE, data + at, k, MPI_DOUBLE, MPI_SUM, comm_);
      if (n == 0) break;
    }
    count(n * sizeof(double), now() - t0, cpuNow() - c0);
  }
  void reduceScatterSum(std::int64_t* data, const std::vector<size_t>& counts) override {
    const double t0 = now(), c0 = cpuNow();
    std::vector<int> recvCounts(counts.size());
    size_t total = 0, before = 0;
    for (size_t r = 0; r < counts.size(); ++r) {
      if (counts[r] > kSlice) throw InvalidArgumentError("reduce-scatter of more than 2^30 values a process");
      recvCounts[r] = static_cast<int>(counts[r]);
      if (r < static_cast<size_t>(rank_)) before += counts[r];
      total += counts[r];
    }
    std::vector<std::int64_t> mine(std::max<size_t>(1, counts[static_cast<size_t>(rank_)]));
    MPI_Reduce_scatter(data, mine.data(), recvCounts.data(), MPI_INT64_T, MPI_SUM, comm_);
    std::copy(mine.begin(), mine.begin() + static_cast<long>(counts[static_cast<size_t>(rank_)]), data + before);
    count(total * sizeof(std::int64_t), now() - t0, cpuNow() - c0);
  }
  void allgather(const std::int64_t* send, size_t n, std::int64_t* recv) override {
    if (n > kSlice) throw InvalidArgumentError("allgather of more than 2^30 values");
    const double t0 = now(), c0 = cpuNow();
    MPI_Allgather(send, static_cast<int>(n), MPI_INT64_T, recv, static_cast<int>(n), MPI_INT64_T, comm_);
    count(n * sizeof(std::int64_t), now() - t0, cpuNow() - c0);
  }
  void broadcast(std::string& bytes, int root) override {
    const double t0 = now(), c0 = cpuNow();
    long long n = static_cast<long long>(bytes.size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, root, comm_);
    bytes.resize(static_cast<size_t>(n));
    for (size_t at = 0; at < bytes.size(); at += kSlice)
      MPI_Bcast(&bytes[at], static_cast<int>(std::min(kSlice, bytes.size() - at)), MPI_CHAR, root, comm_);
    count(rank_ == root ? bytes.size() : 0, now() - t0, cpuNow() - c0);
  }
  void barrier() override {
    const double t0 = now(), c0 = cpuNow();
    MPI_Barrier(comm_);
    count(0, now() - t0, cpuNow() - c0);
  }
  [[noreturn]] void abort(const std::string& message, int code) override {
    std::fprintf(stderr, "%s\n", message.c_str());
    std::fflush(stderr);
    std::fflush(stdout);
    MPI_Abort(MPI_COMM_WORLD, code);  // every process, not only this group's
    std::_Exit(code);  // MPI_Abort does not return; if it did, this process still ends
  }
  std::unique_ptr<Communicator> split(int color, int key) override {
    MPI_Comm part = MPI_COMM_NULL;
    MPI_Comm_split(comm_, color, key, &part);
    return std::make_unique<MpiComm>(part);
  }

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
};

/// MPI_COMM_WORLD, initialised on first use and finalised at exit.
class MpiWorld final : public MpiComm {
 public:
  MpiWorld() : MpiComm((init(), MPI_COMM_WORLD)) {}

 private:
  static void init() {
    // OpenMPI busy-waits in a collective unless told to yield: on a shared or oversubscribed
    // machine the waiting process then takes CPU from the one it waits for (docs/scale-out.md:
    // depth first on 2 processes, 4 s of CPU a process spent polling, 0.4 s yielding). The
    // environment's setting wins.
    setenv("OMPI_MCA_mpi_yield_when_idle", "1", 0);
    int provided = 0;
    // Funnelled: only the thread that called main talks to MPI (TBB's workers and the tasks of a
    // CollectiveBatch never do).
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    std::atexit([] {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized) MPI_Finalize();
    });
  }
};

}  // namespace

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

Communicator& mpiWorld(const std::string& what) {
  if (!launchedByMpi())
    throw InvalidArgumentError(what + " needs an MPI launcher: start it with `mpirun -np N tofcli ...` or `srun tofcli ...` "
                               "(no MPI rank in the environment: OMPI_COMM_WORLD_RANK, PMIX_RANK, PMI_RANK)");
  static MpiWorld world;
  return world;
}

}  // namespace tof::distributed

#include "core/distributed/communicator.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace tof::distributed {
namespace {

class SingleProcess final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void allreduceSum(std::int64_t*, size_t) override {}
  void allreduceSum(double*, size_t) override {}
  void allgather(const std::int64_t* send, size_t count, std::int64_t* recv) override {
    if (count > 0 && send != recv) std::memmove(recv, send, count * sizeof(std::int64_t));
  }
  void broadcast(std::string&, int) override {}
  void barrier() override {}
  [[noreturn]] void abort(const std::string& message, int code) override {
    std::fprintf(stderr, "%s\n", message.c_str());
    std::fflush(stderr);
    std::_Exit(code);
  }
  std::unique_ptr<Communicator> split(int, int) override { return std::make_unique<SingleProcess>(); }
};

}  // namespace

void agree(Communicator& comm, const std::exception_ptr& local) {
  if (comm.size() == 1) {
    if (local) std::rethrow_exception(local);
    return;
  }
  const std::vector<std::int64_t> failed = comm.allgather(static_cast<std::int64_t>(local ? 1 : 0));
  int first = -1;
  for (int r = 0; r < comm.size() && first < 0; ++r)
    if (failed[static_cast<size_t>(r)]) first = r;
  if (first < 0) return;
  std::string message;
  if (comm.rank() == first) {
    try {
      std::rethrow_exception(local);
    } catch (const std::exception& e) {
      message = e.what();
    } catch (...) {
      message = "unknown error";
    }
  }
  comm.broadcast(message, first);
  int others = 0;
  for (int r = first + 1; r < comm.size(); ++r) others += failed[static_cast<size_t>(r)] != 0;
  if (first == 0 && others == comm.size() - 1) throw SharedFailure(0, message);  // every process: a common cause
  throw SharedFailure(first, "process " + std::to_string(first) + " of " + std::to_string(comm.size()) + ": " + message +
                                 (others ? " (and " + std::to_string(others) + " more process" + (others > 1 ? "es" : "") + " failed)" : ""));
}

Communicator& singleProcess() {
  static SingleProcess world;
  return world;
}

}  // namespace tof::distributed

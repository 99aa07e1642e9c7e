// The check scripts/sanitizers/build-tbb-tsan.sh runs on the oneTBB it built: built with
// -fsanitize=thread and run with that library first on LD_LIBRARY_PATH, a parallel_for whose
// tasks each write their own element must give no TSan report (with Debian's libtbb.so.12 it gives
// dozens, TBB's hand-off of the pieces being invisible to TSan), and `racy`, which adds to one
// shared long from every task, must give one (so that the races of a loop body are still found).
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <vector>

int main(int argc, char** argv) {
  const bool racy = argc > 1 && std::strcmp(argv[1], "racy") == 0;
  std::vector<int> out(100000);
  long shared = 0;
  std::atomic<long> total{0};
  for (int round = 0; round < 20; ++round)
    tbb::parallel_for(0, static_cast<int>(out.size()), [&](int i) {
      out[static_cast<size_t>(i)] = i * round;
      if (racy)
        shared += i;
      else
        total += i;
    });
  std::printf("%ld %ld %d\n", shared, total.load(), out[5]);
  return 0;
}

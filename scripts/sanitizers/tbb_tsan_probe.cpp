// The check scripts/sanitizers/build-tbb-tsan.sh runs on the oneTBB it built: built with
// -fsanitize=thread and run with that library first on LD_LIBRARY_PATH, twenty parallel_fors whose
// tasks each write only their own element must give no TSan report (the only ordering between the
// tasks and the thread that waits for them is TBB's; with Debian's libtbb.so.12, which TSan cannot
// see into, it gives dozens), and `racy`, where every task also adds to one shared long, must give
// one, at that line (so that the races of a loop body are still found).
#include <tbb/parallel_for.h>

#include <cstdio>
#include <cstring>
#include <vector>

int main(int argc, char** argv) {
  const bool racy = argc > 1 && std::strcmp(argv[1], "racy") == 0;
  std::vector<int> out(100000);
  long shared = 0;
  for (int round = 0; round < 20; ++round)
    tbb::parallel_for(0, static_cast<int>(out.size()), [&](int i) {
      out[static_cast<size_t>(i)] = i * round;
      if (racy) shared += i;  // the planted race
    });
  long total = 0;
  for (const int v : out) total += v;
  std::printf("%ld %ld\n", shared, total);
  return 0;
}

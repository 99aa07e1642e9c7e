// The check scripts/check-sanitizers.sh tsan runs on tsan.supp before the tests: built with
// -fsanitize=thread and run against the oneTBB built with TSan, on every CPU.
// - `clean`: twenty cv::resize calls to 3840x2160, each followed by a function that writes the
//   stack the resize's loop used. OpenCV's parallel_for_ runs on TBB, but in copies of TBB's
//   templates inlined into Debian's libopencv_core, which is not built with TSan, so TSan does
//   not see the loop's end order the worker threads' last reads of the loop's task_group_context
//   (on the caller's stack) before the caller's next writes there. Without tsan.supp this gives
//   reports with a TBB worker's read of that context on one side; with it, none.
// - `racy`: every piece of a cv::parallel_for_ also adds to one shared long, a race between two
//   accesses of ours, which must still be reported with tsan.supp, at that line.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstring>

namespace {

// (its address goes to a global: TSan does not check a local array whose address stays local)
volatile unsigned* volatile g_stack = nullptr;

__attribute__((noinline)) void writeTheStack(int round) {
  volatile unsigned stack[65536];  // 256 KB below the caller, where the resize's frames were
  g_stack = stack;
  for (int i = 0; i < 65536; ++i) stack[i] = static_cast<unsigned>(round + i);
  g_stack = nullptr;
}

__attribute__((noinline)) int resize4k(const cv::Mat& src) {
  cv::Mat dst;
  cv::resize(src, dst, cv::Size(3840, 2160), 0, 0, cv::INTER_LINEAR);
  return dst.at<cv::Vec3b>(100, 100)[0];
}

}  // namespace

int main(int argc, char** argv) {
  const bool racy = argc > 1 && std::strcmp(argv[1], "racy") == 0;
  cv::Mat src(360, 640, CV_8UC3);
  cv::randu(src, 0, 255);
  long sum = 0;
  long shared = 0;
  for (int round = 0; round < 20; ++round) {
    if (racy)
      cv::parallel_for_(cv::Range(0, 100000), [&](const cv::Range& r) {
        for (int i = r.start; i < r.end; ++i) shared += i;  // the planted race
      });
    else
      sum += resize4k(src);
    writeTheStack(round);
  }
  std::printf("%ld %ld\n", sum, shared);
  return 0;
}

// A project's label PNG (palette PNG, core/io/indexed_png) read directly and as a frame's labels
// on a 32x24 depth grid (core/project loadLabels).
#include "core/io/indexed_png.h"
#include "core/project/project.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  static const tof::project::Project project = [] {
    tof::project::Project p;
    p.folder = (fuzz::scratch() / "project").string();
    p.name = "fuzz";
    p.recordings.push_back({"rec", "rec"});
    if (std::getenv("TOF_FUZZ_SEEDS")) {
      cv::Mat labels(24, 32, CV_16UC1, cv::Scalar(0));
      labels(cv::Rect(4, 4, 10, 8)).setTo(1);
      labels(cv::Rect(16, 10, 12, 10)).setTo(2);
      tof::labels::ClassTable classes;
      classes.add("table", {200, 30, 30});
      classes.add("cup", {30, 200, 30});
      const std::string tmp = (fuzz::scratch() / "seed.png").string();
      tof::io::writeIndexedPng(tmp, labels, tof::io::paletteOf(classes));
      fuzz::dumpSeed("fixture_labels.png", fuzz::readBytes(tmp));
    }
    return p;
  }();
  const std::string path = tof::project::labelPath(project, "rec", 0);
  fuzz::writeFile(std::filesystem::relative(path, fuzz::scratch()).string(), data, size);
  fuzz::refusedIsFine([&] { (void)tof::io::readIndexedPng(path); });
  fuzz::refusedIsFine([&] { (void)tof::project::loadLabels(project, "rec", 0, 32, 24); });
  return 0;
}

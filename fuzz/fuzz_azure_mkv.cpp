// The Azure Kinect .mkv demuxer path (core/importers/detail/azure_mkv, FFmpeg's demuxer): the
// track headers and packet times, then the first and last captures' images.
#include "core/importers/detail/azure_mkv.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  const std::string path = fuzz::writeFile("recording.mkv", data, size);
  fuzz::refusedIsFine([&] {
    const importers::MkvLayout layout = importers::scanAzureMkv(path);
    if (layout.captures.empty()) return;
    fuzz::refusedIsFine([&] { (void)importers::readAzureMkvCapture(path, layout.captures.front()); });
    fuzz::refusedIsFine([&] { (void)importers::readAzureMkvCapture(path, layout.captures.back()); });
  });
  return 0;
}

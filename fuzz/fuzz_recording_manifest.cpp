// recording.json: the bytes are the manifest of a recording whose calibration and frame files
// are valid; the reader opens it (checking frame sizes) and reads the first and last frames.
#include "recording_fixture.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  static const std::string folder = [] {
    const std::string f = fuzz::makeRecording("manifest", tof::io::DepthEncoding::Float32Tiff);
    fuzz::dumpSeed("fixture_recording.json", fuzz::readBytes(f + "/recording.json"));
    return f;
  }();
  fuzz::writeFile("manifest/recording.json", data, size);
  fuzz::refusedIsFine([&] {
    tof::io::RecordingReader reader(folder);
    if (reader.frameCount() == 0) return;
    fuzz::refusedIsFine([&] { (void)reader.readFrame(0); });
    fuzz::refusedIsFine([&] { (void)reader.readDepth(reader.frameCount() - 1); });
  });
  return 0;
}

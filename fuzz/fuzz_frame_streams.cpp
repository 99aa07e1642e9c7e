// A frame's streams: the first byte picks one image file of frame 0 of a valid recording (float
// TIFF or 16-bit PNG depth, amplitude, confidence, colour, ground truth), the rest replaces it;
// the reader decodes the frame with the recording's expectations (size and type from the rig).
#include "recording_fixture.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  struct Target {
    std::string folder, path, original;
  };
  static const std::vector<Target> targets = [] {
    std::vector<Target> t;
    for (const auto& [name, encoding] : {std::pair{"tiff", tof::io::DepthEncoding::Float32Tiff}, std::pair{"png", tof::io::DepthEncoding::Uint16PngMm}}) {
      const std::string folder = fuzz::makeRecording(std::string("frames_") + name, encoding);
      for (const auto& [path, bytes] : fuzz::recordingFiles(folder))
        if (path.find("000000") != std::string::npos) t.push_back({folder, path, bytes});
    }
    for (size_t i = 0; i < t.size(); ++i) fuzz::dumpSeed("fixture_" + std::to_string(i), std::string(1, char(i)) + t[i].original);
    return t;
  }();
  static const tof::io::RecordingReader tiff(targets.front().folder), png(targets.back().folder);
  if (size == 0) return 0;
  const Target& t = targets[data[0] % targets.size()];
  fuzz::restoreFile(t.path, std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  const tof::io::RecordingReader& reader = t.folder == tiff.folder() ? tiff : png;
  fuzz::refusedIsFine([&] { (void)reader.readFrame(0); });
  fuzz::refusedIsFine([&] { (void)reader.readDepth(0); });
  fuzz::restoreFile(t.path, t.original);
  return 0;
}

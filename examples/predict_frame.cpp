// Example consumer of the installed runtime (find_package(ToFWorkbench), ToF::runtime): applies
// a model to one frame saved as .npy arrays and prints what it found.
//
//   tof_predict_frame MODEL.tofforest CALIBRATION.json FRAME_DIR [EXPECTED_DIR]
//
// FRAME_DIR holds depth.npy (float32 H x W, metres), optionally amplitude.npy (uint16 H x W) and
// colourK.npy (uint8 h x w x 3, BGR) for the colour camera K the model reads. With EXPECTED_DIR
// (labels.npy, posteriors.npy, entropy.npy from `tofcli predict` of the same frame) it also says
// whether the numbers are bit-for-bit the same.
#include <tof/runtime.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include "npy_read.hpp"

namespace {

bool exists(const std::string& path) { return std::ifstream(path).good(); }

template <class T>
bool sameBits(const std::vector<T>& got, const npy::Array& want) {
  return want.bytes.size() == got.size() * sizeof(T) && std::memcmp(want.bytes.data(), got.data(), want.bytes.size()) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: %s MODEL.tofforest CALIBRATION.json FRAME_DIR [EXPECTED_DIR]\n", argv[0]);
    return 2;
  }
  try {
    const tof::runtime::Model model(argv[1]);
    const tof::runtime::Calibration rig = tof::runtime::Calibration::load(argv[2]);
    const std::string dir = argv[3];

    const npy::Array depth = npy::read(dir + "/depth.npy");
    tof::runtime::FrameInput frame;
    frame.depth = {depth.as<float>(), static_cast<int>(depth.shape[1]), static_cast<int>(depth.shape[0])};
    npy::Array amplitude, colour;
    if (exists(dir + "/amplitude.npy")) {
      amplitude = npy::read(dir + "/amplitude.npy");
      frame.amplitude = {amplitude.as<std::uint16_t>(), static_cast<int>(amplitude.shape[1]), static_cast<int>(amplitude.shape[0])};
    }
    if (model.needsColour()) {
      colour = npy::read(dir + "/colour" + std::to_string(model.colourCamera()) + ".npy");
      frame.colour = {colour.as<std::uint8_t>(), static_cast<int>(colour.shape[1]), static_cast<int>(colour.shape[0])};
      frame.colourOrder = tof::runtime::ColourOrder::Bgr;
    }

    const tof::runtime::Prediction out = model.predict(frame, rig);
    std::printf("runtime %s: %dx%d, %d classes, %d pixels classified\n", tof::runtime::version(), out.width, out.height,
                out.classCount, out.classifiedPixels);
    std::map<int, long> count;
    for (std::uint16_t id : out.labels) ++count[id];
    for (const tof::runtime::ClassInfo& c : model.classes()) std::printf("  %-12s %6ld pixels\n", c.name.c_str(), count[c.id]);
    double entropy = 0;
    long valid = 0;
    for (float e : out.entropy)
      if (std::isfinite(e)) entropy += e, ++valid;
    std::printf("  no depth     %6ld pixels\n  mean entropy %.4f bits\n", count[0], valid ? entropy / static_cast<double>(valid) : 0.0);

    if (argc == 5) {
      const std::string want = argv[4];
      const bool labels = sameBits(out.labels, npy::read(want + "/labels.npy"));
      const bool posteriors = sameBits(out.posteriors, npy::read(want + "/posteriors.npy"));
      const bool entropyEqual = sameBits(out.entropy, npy::read(want + "/entropy.npy"));
      std::printf("bit-equal to tofcli predict: labels %s, posteriors %s, entropy %s\n", labels ? "yes" : "NO",
                  posteriors ? "yes" : "NO", entropyEqual ? "yes" : "NO");
      if (!labels || !posteriors || !entropyEqual) return 1;
    }
    return 0;
  } catch (const tof::runtime::Error& e) {
    std::fprintf(stderr, "tof_predict_frame: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tof_predict_frame: %s\n", e.what());
    return 1;
  }
}

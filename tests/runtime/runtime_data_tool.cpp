// Test data for the runtime tests, from core's readers: a recording frame as the .npy arrays a
// runtime user would hand over, and tofcli predict's label PNG as .npy.
//   runtime_data_tool frame RECORDING INDEX OUTDIR   -> depth.npy (float32 H x W), amplitude.npy
//                                                      (uint16 H x W), colourK.npy (uint8 h x w x 3, BGR)
//   runtime_data_tool labels LABELS.png OUT.npy      -> uint16 H x W class ids
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/io/frame.h"
#include "core/io/indexed_png.h"
#include "core/io/recording.h"

namespace {

void writeNpy(const std::string& path, const cv::Mat& m) {
  const char* descr = m.depth() == CV_32F ? "<f4" : m.depth() == CV_16U ? "<u2" : "|u1";
  std::string shape = "(" + std::to_string(m.rows) + ", " + std::to_string(m.cols);
  shape += m.channels() > 1 ? ", " + std::to_string(m.channels()) + ")" : ")";
  std::string header = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const auto n = static_cast<unsigned short>(header.size());
  const char len[2] = {static_cast<char>(n & 0xff), static_cast<char>(n >> 8)};
  out.write(len, 2);
  out << header;
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  out.write(reinterpret_cast<const char*>(c.data), static_cast<std::streamsize>(c.total() * c.elemSize()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "frame" && argc == 5) {
      const tof::io::RecordingReader reader(argv[2]);
      const tof::io::Frame f = reader.readFrame(std::stoi(argv[3]));
      const std::string dir = argv[4];
      writeNpy(dir + "/depth.npy", f.depth);
      if (!f.amplitude.empty()) writeNpy(dir + "/amplitude.npy", f.amplitude);
      for (size_t k = 0; k < f.colour.size(); ++k) writeNpy(dir + "/colour" + std::to_string(k) + ".npy", f.colour[k]);
      return 0;
    }
    if (mode == "labels" && argc == 4) {
      cv::Mat labels;
      tof::io::readIndexedPng(argv[2]).indices.convertTo(labels, CV_16U);
      writeNpy(argv[3], labels);
      return 0;
    }
    std::fprintf(stderr, "usage: runtime_data_tool frame RECORDING INDEX OUTDIR | labels LABELS.png OUT.npy\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "runtime_data_tool: %s\n", e.what());
    return 1;
  }
}

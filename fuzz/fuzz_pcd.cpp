// PCD header and body (core/importers/detail/pcd_frames): the header is parsed and checked
// against the file, then the organized cloud is loaded (ascii, binary, binary_compressed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/importers/detail/pcd_frames.h"
#include "fuzz_support.h"

namespace {

// Seeds of a few hundred bytes: a 4x3 organized cloud (x y z rgb, one invalid point) in each of
// the three DATA kinds, so that the fuzzer spends its time in the readers' code paths rather
// than in the real clouds' thousands of points (a few hundred executions a second with those).
void dumpSeeds() {
  constexpr int w = 4, h = 3;
  float values[4][w * h];  // field-major: x, y, z, rgb
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      const float z = 1.0f + 0.01f * static_cast<float>(u);
      values[0][i] = i == 5 ? NAN : (static_cast<float>(u) - 1.5f) * 0.01f * z;
      values[1][i] = i == 5 ? NAN : (static_cast<float>(v) - 1.0f) * 0.01f * z;
      values[2][i] = i == 5 ? NAN : z;
      const std::uint32_t rgb = 0x102030u + 0x050505u * static_cast<std::uint32_t>(i);
      std::memcpy(&values[3][i], &rgb, 4);
    }
  const auto header = [&](const char* data) {
    return std::string("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\n"
                       "TYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 4\nHEIGHT 3\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 12\nDATA ") +
           data + "\n";
  };
  std::string ascii = header("ascii"), binary = header("binary"), fieldMajor;
  for (int i = 0; i < w * h; ++i) {
    char line[160];
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g\n", values[0][i], values[1][i], values[2][i], values[3][i]);
    ascii += line;
    for (int f = 0; f < 4; ++f) binary.append(reinterpret_cast<const char*>(&values[f][i]), 4);
  }
  for (int f = 0; f < 4; ++f) fieldMajor.append(reinterpret_cast<const char*>(values[f]), sizeof values[f]);
  // LZF of literal runs only (a control byte of run length - 1, then up to 32 bytes), which
  // liblzf and PCL read as any other LZF stream.
  std::string lzf;
  for (size_t at = 0; at < fieldMajor.size(); at += 32) {
    const size_t n = std::min<size_t>(32, fieldMajor.size() - at);
    lzf += static_cast<char>(n - 1);
    lzf.append(fieldMajor, at, n);
  }
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), static_cast<std::uint32_t>(fieldMajor.size())};
  const std::string compressed = header("binary_compressed") + std::string(reinterpret_cast<const char*>(sizes), 8) + lzf;
  tof::fuzz::dumpSeed("small_ascii.pcd", ascii);
  tof::fuzz::dumpSeed("small_binary.pcd", binary);
  tof::fuzz::dumpSeed("small_binary_compressed.pcd", compressed);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tof;
  static const bool seeded = (dumpSeeds(), true);
  (void)seeded;
  const std::string path = fuzz::writeFile("cloud.pcd", data, size);
  fuzz::refusedIsFine([&] { (void)importers::checkPcd(path); });
  fuzz::refusedIsFine([&] { (void)importers::loadPcdFrame(path); });
  return 0;
}

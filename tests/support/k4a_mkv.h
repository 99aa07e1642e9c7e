#pragma once
// Azure Kinect recordings as k4arecorder lays them out (Matroska: tracks COLOR, DEPTH and IR of
// codec V_MS/VFW/FOURCC with a BITMAPINFOHEADER naming 'MJPG' / 'BGRA' / 'b16g', the factory
// calibration as the attachment calibration.json, one cluster per capture, Cues), written from
// images of any size. The structure follows ../shared/data/azure_kinect_pyk4a/recording.mkv
// (k4arecord 1.4.1; its element tree was read to make this), so that the core reader is tested
// without that file (CI has no ../shared/data) and the fuzzer gets seeds of a few kilobytes
// (fuzz/fuzz_azure_mkv.cpp) instead of the real file's megabyte. Header-only: the fuzz build
// (tof_core and fuzz/ only) includes it too.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tof::test::k4a {

/// One capture: its time on the recording's clock (microseconds, k4arecorder's timecode unit)
/// and each image's packet as stored (16-bit big-endian depth and IR, a JPEG or BGRA colour
/// image). An empty packet leaves that image out of the capture.
struct Capture {
  std::int64_t us = 0;
  std::string depth, ir, colour;
  int colourOffsetUs = 0;  ///< the colour image's time relative to the depth image's
};

struct Recording {
  int depthWidth = 0, depthHeight = 0;
  bool depthTrack = true;        ///< false: a file with no DEPTH track (bad input)
  bool irTrack = true;
  std::string depthFourcc = "b16g";
  std::string colourFourcc;      ///< "MJPG", "BGRA"; empty: no COLOR track
  int colourWidth = 0, colourHeight = 0;
  std::string calibrationJson;   ///< the attachment calibration.json; empty: none
  bool cues = true;              ///< an index of the captures (k4arecorder writes one)
  std::vector<Capture> captures;
};

/// A CV_16UC1 image as k4arecorder stores it (16-bit big-endian, row after row).
inline std::string big16(const cv::Mat& image) {
  std::string s;
  s.reserve(image.total() * 2);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const std::uint16_t v = image.at<std::uint16_t>(y, x);
      s += static_cast<char>(v >> 8);
      s += static_cast<char>(v & 0xff);
    }
  return s;
}

namespace ebml {

inline std::string id(std::uint32_t v) {  // an element ID, its length marker included
  std::string s;
  for (int shift = 24; shift >= 0; shift -= 8)
    if (s.size() || (v >> shift) & 0xff || shift == 0) s += static_cast<char>((v >> shift) & 0xff);
  return s;
}
inline std::string size(std::uint64_t n) {  // the shortest vint (all ones is reserved)
  int len = 1;
  while (len < 8 && n >= (std::uint64_t(1) << (7 * len)) - 1) ++len;
  std::string s(static_cast<size_t>(len), '\0');
  for (int i = 0; i < len; ++i) s[static_cast<size_t>(len - 1 - i)] = static_cast<char>((n >> (8 * i)) & 0xff);
  s[0] = static_cast<char>(static_cast<unsigned char>(s[0]) | (0x80 >> (len - 1)));
  return s;
}
inline std::string element(std::uint32_t i, const std::string& payload) { return id(i) + size(payload.size()) + payload; }
inline std::string uint(std::uint32_t i, std::uint64_t v, int width = 0) {  // width 0: as few bytes as v needs
  std::string s;
  for (int shift = 56; shift >= 0; shift -= 8)
    if (s.size() || (v >> shift) & 0xff || shift == 0 || (width && shift < 8 * width)) s += static_cast<char>((v >> shift) & 0xff);
  return element(i, s);
}
inline std::string le32(std::uint32_t v) {
  return {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff), static_cast<char>((v >> 16) & 0xff),
          static_cast<char>(v >> 24)};
}

}  // namespace ebml

/// The file's bytes.
inline std::string write(const Recording& r) {
  using namespace ebml;
  const std::string header = element(0x1A45DFA3, uint(0x4286, 1) + uint(0x42F7, 1) + uint(0x42F2, 4) + uint(0x42F3, 8) +
                                                     element(0x4282, "matroska") + uint(0x4287, 4) + uint(0x4285, 2));
  const std::string info = element(0x1549A966, uint(0x2AD7B1, 1000) + element(0x4D80, "tof-workbench tests") +
                                                   element(0x5741, "k4arecord-1.4.1 layout"));
  // Track numbers as k4arecorder gives them: COLOR first when there is one.
  int next = 1;
  const int colour = r.colourFourcc.empty() ? 0 : next++;
  const int depth = r.depthTrack ? next++ : 0;
  const int ir = r.irTrack ? next++ : 0;
  const auto track = [&](int number, const char* name, const std::string& fourcc, int w, int h, int bits) {
    const std::string bitmap = le32(40) + le32(static_cast<std::uint32_t>(w)) + le32(static_cast<std::uint32_t>(h)) +
                               std::string("\x01\x00", 2) + std::string(1, static_cast<char>(bits)) + std::string(1, '\0') +
                               (fourcc + std::string(4, '\0')).substr(0, 4) +
                               le32(static_cast<std::uint32_t>(w * h * bits / 8)) + std::string(16, '\0');
    return element(0xAE, uint(0xD7, static_cast<std::uint64_t>(number)) + uint(0x73C5, 0x1000u + static_cast<std::uint64_t>(number)) +
                             uint(0x83, 1) + element(0x86, "V_MS/VFW/FOURCC") + element(0x536E, name) +
                             element(0x63A2, bitmap) +
                             element(0xE0, uint(0xB0, static_cast<std::uint64_t>(w)) + uint(0xBA, static_cast<std::uint64_t>(h))));
  };
  std::string tracks;
  if (colour) tracks += track(colour, "COLOR", r.colourFourcc, r.colourWidth, r.colourHeight, r.colourFourcc == "BGRA" ? 32 : 24);
  if (depth) tracks += track(depth, "DEPTH", r.depthFourcc, r.depthWidth, r.depthHeight, 16);
  if (ir) tracks += track(ir, "IR", "b16g", r.depthWidth, r.depthHeight, 16);
  std::string head = info + element(0x1654AE6B, tracks);
  if (!r.calibrationJson.empty())
    head += element(0x1941A469, element(0x61A7, element(0x466E, "calibration.json") +
                                                    element(0x4660, "application/octet-stream") +
                                                    element(0x465C, r.calibrationJson) + uint(0x46AE, 0x5eed)));
  std::vector<std::string> clusters;
  for (const Capture& c : r.captures) {
    const auto block = [](int number, int relativeUs, const std::string& data) {
      const auto rel = static_cast<std::uint16_t>(static_cast<std::int16_t>(relativeUs));
      return element(0xA3, std::string(1, static_cast<char>(0x80 | number)) + static_cast<char>(rel >> 8) +
                               static_cast<char>(rel & 0xff) + std::string(1, static_cast<char>(0x80)) + data);
    };
    std::string body = uint(0xE7, static_cast<std::uint64_t>(c.us));
    if (colour && !c.colour.empty()) body += block(colour, c.colourOffsetUs, c.colour);
    if (depth && !c.depth.empty()) body += block(depth, 0, c.depth);
    if (ir && !c.ir.empty()) body += block(ir, 0, c.ir);
    clusters.push_back(element(0x1F43B675, body));
  }
  // The index, before the clusters (so that its positions, 8 bytes each, are known): each
  // capture's cluster, relative to the segment's data, on the depth track.
  const auto cues = [&](const std::vector<std::uint64_t>& positions) {
    std::string points;
    for (size_t i = 0; i < r.captures.size(); ++i)
      points += element(0xBB, uint(0xB3, static_cast<std::uint64_t>(r.captures[i].us)) +
                                  element(0xB7, uint(0xF7, static_cast<std::uint64_t>(depth ? depth : 1)) + uint(0xF1, positions[i], 8)));
    return element(0x1C53BB6B, points);
  };
  std::vector<std::uint64_t> positions(r.captures.size(), 0);
  if (r.cues && !r.captures.empty()) {
    std::uint64_t at = head.size() + cues(positions).size();
    for (size_t i = 0; i < clusters.size(); ++i) positions[i] = at, at += clusters[i].size();
    head += cues(positions);
  }
  std::string segment = head;
  for (const std::string& c : clusters) segment += c;
  return header + element(0x18538067, segment);
}

}  // namespace tof::test::k4a

#pragma once
// A small valid recording (32x24 ToF, one 64x48 colour camera, amplitude, confidence and ground
// truth, two frames) written once into the scratch folder with the core writer, so that a target
// can replace one of its files with the fuzzer's bytes.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "core/io/recording.h"
#include "fuzz_support.h"

namespace tof::fuzz {

inline std::string makeRecording(const std::string& name, io::DepthEncoding encoding) {
  namespace fs = std::filesystem;
  const fs::path folder = scratch() / name;
  if (fs::exists(folder / "recording.json")) return folder.string();
  io::RecordingInfo info;
  info.name = name;
  info.depthEncoding = encoding;
  info.hasAmplitude = true;
  info.hasConfidence = true;
  info.hasGroundTruth = true;
  info.classes.add("table", {200, 30, 30});
  info.rig.name = "fuzz rig";
  info.rig.tof = CameraModel("tof", 32, 24, {30, 30, 16, 12});
  ColourCamera c;
  c.camera = CameraModel("colour", 64, 48, {60, 60, 32, 24});
  info.rig.colour.push_back(c);
  io::RecordingWriter writer(folder.string(), info, true);
  for (int i = 0; i < 2; ++i) {
    io::Frame f;
    f.depth = cv::Mat(24, 32, CV_32FC1, cv::Scalar(1.0f + 0.1f * i));
    f.amplitude = cv::Mat(24, 32, CV_16UC1, cv::Scalar(1000));
    f.confidence = cv::Mat(24, 32, CV_16UC1, cv::Scalar(50));
    f.groundTruth = cv::Mat(24, 32, CV_16UC1, cv::Scalar(1));
    f.colour.push_back(cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 20, 30)));
    f.tofTimestampNs = 33'000'000LL * i;
    f.colourTimestampNs.push_back(33'000'000LL * i);
    writer.addFrame(f);
  }
  writer.commit();
  return folder.string();
}

/// Every file of the recording but its manifest and calibration, with its bytes.
inline std::map<std::string, std::string> recordingFiles(const std::string& folder) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(folder)) {
    if (!e.is_regular_file() || e.path().extension() == ".json") continue;
    std::ifstream in(e.path(), std::ios::binary);
    files[e.path().string()] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return files;
}

inline void restoreFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace tof::fuzz

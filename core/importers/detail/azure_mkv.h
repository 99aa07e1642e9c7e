#pragma once
// Core-internal: Azure Kinect recordings as k4arecorder writes them (Matroska: a DEPTH and an IR
// track of 16-bit images, a COLOR track of MJPEG or BGRA images, the factory calibration as the
// attachment calibration.json), read through FFmpeg's demuxer. Images are taken from the
// packets as they are stored (16-bit big-endian, JPEG); nothing is re-encoded.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tof::importers {

struct MkvCapture {
  std::int64_t depthNs = 0;   ///< the depth image's timestamp on the recording's clock
  std::int64_t colourNs = -1; ///< the colour image paired with it, -1 if none within half a frame
};

struct MkvLayout {
  int depthWidth = 0, depthHeight = 0, colourWidth = 0, colourHeight = 0;
  bool hasIr = false, hasColour = false;
  std::string colourCodec;     ///< "MJPEG" or "BGRA"
  std::string calibrationJson; ///< the attachment's text, empty if the file has none
  std::vector<MkvCapture> captures;
  int unpairedColour = 0;      ///< colour images with no depth image near them
};

/// Reads the track headers and every packet's timestamp (not the images). BadInputError naming
/// the file when it is not Matroska, has no DEPTH track, a track's images are not the type
/// k4arecorder writes or larger than the frame bounds (core/io/frame.h), or a packet has no
/// usable timestamp.
MkvLayout scanAzureMkv(const std::string& path);

struct MkvImages {
  cv::Mat depth;   ///< CV_16UC1 millimetres as recorded (0 invalid)
  cv::Mat ir;      ///< CV_16UC1, empty without an IR track
  cv::Mat colour;  ///< CV_8UC3 BGR, empty without a colour image for this capture
};

/// The images of one capture (as listed by scanAzureMkv), sized and typed by the file's own
/// track headers. BadInputError naming the file and the time when a packet is missing, cut
/// short, of another size than its track's (checked before a JPEG is decoded) or cannot be
/// decoded.
MkvImages readAzureMkvCapture(const std::string& path, const MkvCapture& capture);

}  // namespace tof::importers

#include "core/importers/image_frames.h"

#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/error/errors.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/label_classes.h"
#include "core/io/exr_depth.h"
#include "core/io/image_io.h"
#include "core/io/indexed_png.h"
#include "core/io/npy.h"

namespace tof::importers {

namespace {

constexpr float kFarInvalidM = 65504.0f;

std::string sizeText(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// Every frame's images against the first frame's sizes, from their headers: mixed resolutions
// are refused before anything is converted (0.02 ms a file; docs/recordings.md).
void checkFrameSizes(const ImportPlan& plan, cv::Size depth, cv::Size colour) {
  const ImportFrameSource& first = plan.frames.front();
  auto check = [&](const ImportFrameSource& f, const std::string& file, const char* role, cv::Size expected,
                   const std::string& firstFile) {
    if (file.empty()) return;
    const cv::Size size = frameImageSize(file, role);
    if (size != expected)
      throw BadInputError(file, "frame " + f.key + "'s " + role + " image is " + sizeText(size) + ", the first frame's (" +
                                    firstFile + ") " + sizeText(expected) +
                                    ": mismatched image sizes within one recording (import each resolution separately)");
  };
  for (const ImportFrameSource& f : plan.frames) {
    check(f, f.depth, "depth", depth, first.depth);
    check(f, f.amplitude, "amplitude", depth, first.depth);
    check(f, f.confidence, "confidence", depth, first.depth);
    check(f, f.labels, "label", depth, first.depth);
    if (colour.width > 0) check(f, f.colour, "colour", colour, first.colour);
  }
}

// A frame's file against the size the plan found for it, from its header, before it is decoded:
// the plan compared every file's header with the first frame's, but a file replaced since (a
// folder refilled, a copy still being written) is refused here too, so a header that claims
// 30000x30000 is not decoded into 1.8 GB first (the codecs' own bound is 2^30 pixels).
void checkStillSized(const std::string& file, const char* role, cv::Size expected) {
  const cv::Size size = frameImageSize(file, role);
  if (size != expected)
    throw BadInputError(file, std::string(role) + " image is " + sizeText(size) + ", the recording's " + role + " images are " +
                                  sizeText(expected) + ": mismatched image sizes within one recording (was it replaced after the import was planned?)");
}

// Amplitude or confidence: 16-bit grey on the depth grid (8-bit scaled up).
cv::Mat readGrey16(const ImportPlan& plan, const std::string& path, const char* what) {
  const bool npy = extensionOf(path) == ".npy";
  cv::Mat a = npy ? io::readNpyImage(path) : io::readImageChecked(path, {0, 0, -1, what});
  if (a.type() == CV_8UC1) a.convertTo(a, CV_16U, 257.0);
  if (a.type() != CV_16UC1 && npy)
    throw BadInputError(path, std::string(what) + " array is " + npyTypeName(a.type()) + "; expected uint8 or uint16");
  if (a.type() != CV_16UC1)
    throw BadInputError(path, std::string(what) + " image is " + io::describeImageType(a.type()) + "; expected 8 or 16-bit grey");
  checkOnDepthGrid(plan, a, path, what);
  return a;
}

// A depth image in metres: float images as they are (0, negative, NaN, infinite and from half
// float's largest value, 65504, on invalid: renderers write 1e10 or inf where a ray hit
// nothing), 16-bit ones through the plan's convention; distances along the ray made z.
cv::Mat depthInMetres(const ImportPlan& plan, const std::string& path) {
  const cv::Mat raw = readRawDepth(path);
  checkOnDepthGrid(plan, raw, path, "depth image");
  cv::Mat depth;
  if (raw.type() == CV_32FC1) {
    depth = raw.clone();
    for (int y = 0; y < depth.rows; ++y) {
      float* row = depth.ptr<float>(y);
      for (int x = 0; x < depth.cols; ++x)
        if (!(row[x] > 0.0f && row[x] < kFarInvalidM)) row[x] = NAN;
    }
  } else {
    depth = decodeDepth(raw, plan.depth);
  }
  if (plan.radialDistance) {
    // Distance along the ray to z: divide by the length of the ray through the pixel (z = 1).
    const CameraModel& tof = plan.info.rig.tof;
    for (int y = 0; y < depth.rows; ++y)
      for (int x = 0; x < depth.cols; ++x) {
        float& d = depth.at<float>(y, x);
        if (std::isfinite(d)) d = static_cast<float>(d / tof.ray(Eigen::Vector2d(x, y)).norm());
      }
  }
  return depth;
}

}  // namespace

std::string npyTypeName(int type) {
  switch (CV_MAT_DEPTH(type)) {
    case CV_8U: return "uint8 (or bool)";
    case CV_16U: return "uint16";
    case CV_16S: return "int16";
    case CV_32S: return "int32 (or int64)";
    case CV_32F: return "float32";
    case CV_64F: return "float64";
    default: return io::describeImageType(type);
  }
}

cv::Size frameImageSize(const std::string& path, const std::string& role) {
  const std::string ext = extensionOf(path);
  if (ext == ".npy") return io::readNpyImageSize(path);
  if (ext == ".exr") return io::readExrSize(path);
  return io::readImageSize(path, role);
}

cv::Mat readColour(const std::string& path) {
  cv::Mat m = io::readImageChecked(path, {0, 0, -1, "colour"});
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) throw BadInputError(path, "colour image is " + io::describeImageType(m.type()) + "; expected 8 bits");
  if (m.channels() == 1) cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  return m;
}

cv::Mat readRawDepth(const std::string& path, std::string* how) {
  const std::string ext = extensionOf(path);
  if (ext == ".npy") {
    cv::Mat m = io::readNpyImage(path);
    if (how)
      *how = "depth arrays (.npy) are " + npyTypeName(m.type()) + (m.depth() == CV_16U ? "" : ": read as metres");
    if (m.depth() == CV_64F) m.convertTo(m, CV_32F);
    if (m.type() != CV_16UC1 && m.type() != CV_32FC1)
      throw BadInputError(
          path, "depth array is " + npyTypeName(m.type()) +
                    "; expected float32 or float64 metres, or uint16 (millimetres unless a depth scale is given)");
    return m;
  }
  if (ext == ".exr") {
    io::ExrDepth d = io::readExrDepth(path);
    if (how) *how = "depth images are OpenEXR, channel " + d.channel + ": read as metres";
    return d.depth;
  }
  const cv::Mat m = io::readImageChecked(path, {0, 0, -1, "depth"});
  if (m.type() != CV_16UC1 && m.type() != CV_32FC1)
    throw BadInputError(path, "depth image is " + io::describeImageType(m.type()) +
                                  "; expected 16-bit unsigned (PNG/TIFF/PGM) or 32-bit float (TIFF, metres)");
  return m;
}

cv::Mat readLabelImage(const std::string& path, std::vector<labels::Rgb>* palette) {
  if (extensionOf(path) == ".npy") {
    // Class indices as an integer array; any integer type whose values fit 0..65535.
    cv::Mat m = io::readNpyImage(path);
    if (m.depth() == CV_32F || m.depth() == CV_64F)
      throw BadInputError(path, "label array is " + npyTypeName(m.type()) + "; expected integer class indices");
    if (m.depth() == CV_16S || m.depth() == CV_32S) {
      double lo = 0, hi = 0;
      cv::Point at;
      cv::minMaxLoc(m, &lo, &hi, &at);
      if (lo < 0)
        throw BadInputError(path, "label array holds " + std::to_string(static_cast<long>(lo)) + " at pixel (" +
                                      std::to_string(at.x) + ", " + std::to_string(at.y) +
                                      "); class indices are 0..65535");
      cv::minMaxLoc(m, &lo, &hi, nullptr, &at);
      if (hi > 65535)
        throw BadInputError(path, "label array holds " + std::to_string(static_cast<long>(hi)) + " at pixel (" +
                                      std::to_string(at.x) + ", " + std::to_string(at.y) +
                                      "); class indices are 0..65535");
      m.convertTo(m, CV_16U);
    }
    return m;
  }
  // A palette PNG keeps its indices (OpenCV would expand it to colour); anything else as stored.
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  if (in && std::string(sig + 1, 3) == "PNG") {
    try {
      io::IndexedImage im = io::readIndexedPng(path);
      if (palette) *palette = im.palette;
      return im.indices;
    } catch (const BadInputError&) {
      // not 8-bit palette/grey: a 16-bit PNG, read below
    }
  }
  cv::Mat m = io::readImageChecked(path, {0, 0, -1, "label"});
  if (m.type() != CV_8UC1 && m.type() != CV_16UC1)
    throw BadInputError(path, "label image is " + io::describeImageType(m.type()) +
                                  "; expected class indices (palette PNG or 8/16-bit greyscale)");
  return m;
}

void checkOnDepthGrid(const ImportPlan& plan, const cv::Mat& m, const std::string& path, const std::string& what) {
  const int w = plan.info.rig.tof.width(), h = plan.info.rig.tof.height();
  if (m.cols != w || m.rows != h)
    throw BadInputError(path, what + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                  ", the recording's depth images are " + std::to_string(w) + "x" + std::to_string(h) +
                                  ": mismatched image sizes within one recording");
}

// 16-bit depth whose values never exceed 255 over the first frames: depths of at most 0.255 m
// (in millimetres) from a Kinect or RealSense mean 8-bit depth saved as 16-bit (or a depth
// scale lost). A note the user sees before importing, not a refusal: near-range ToF cameras
// (pmd pico flexx from 0.1 m) and depth in centimetres can hold such values legitimately.
void warnIfEightBitDepth(ImportPlan& plan, const cv::Mat& firstRaw) {
  constexpr int kFrames = 3;
  double largest = 0;
  cv::minMaxLoc(firstRaw, nullptr, &largest);
  const size_t n = std::min<size_t>(kFrames, plan.frames.size());
  for (size_t i = 1; i < n && largest <= 255; ++i) {
    const cv::Mat raw = readRawDepth(plan.frames[i].depth);
    if (raw.type() != CV_16UC1) return;
    double hi = 0;
    cv::minMaxLoc(raw, nullptr, &hi);
    largest = std::max(largest, hi);
  }
  if (largest > 255 || largest * plan.depth.metresPerUnit > 0.2555) return;
  std::ostringstream s;
  s.precision(3);
  s << "warning: " << plan.frames.front().depth << ": no value of the 16-bit depth images exceeds 255 over the first "
    << n << " frame" << (n == 1 ? "" : "s") << " (the largest is " << static_cast<int>(largest) << ", "
    << largest * plan.depth.metresPerUnit << " m as " << plan.depth.describe()
    << "): 8-bit depth saved as 16-bit? Check the source, or give its depth scale (--depth-scale)";
  plan.note(Text::verbatim(s.str()));
}

// ---------------------------------------------------------------------------- the base format

DepthConvention ImageFramesImporter::depthConvention() const { return {DepthCoding::Linear, 0.001}; }

KnownCameras ImageFramesImporter::knownCameras(ImportPlan&, int, int, int, int) const { return {}; }

void ImageFramesImporter::planCameras(ImportPlan& plan, ImportContext& context) const {
  // Sizes from the headers first: a frame too large is refused before it is decoded, and
  // mixed resolutions before anything is converted.
  const ImportFrameSource& first = plan.frames.front();
  const cv::Size depthSize = frameImageSize(first.depth, "depth");
  io::checkFrameSizeBound(first.depth, depthSize.width, depthSize.height, false, "depth");
  cv::Size colourSize;
  if (!first.colour.empty()) {
    colourSize = frameImageSize(first.colour, "colour");
    io::checkFrameSizeBound(first.colour, colourSize.width, colourSize.height, true, "colour");
  }
  checkFrameSizes(plan, depthSize, colourSize);
  std::string how;
  const cv::Mat d = readRawDepth(first.depth, &how);
  const int w = d.cols, h = d.rows;
  int cw = 0, ch = 0;
  if (!first.colour.empty()) {
    const cv::Mat c = readColour(first.colour);
    cw = c.cols;
    ch = c.rows;
  }
  if (d.type() == CV_16UC1) context.firstRawDepth = d;
  plan.info.hasAmplitude = !first.amplitude.empty();
  plan.info.hasConfidence = !first.confidence.empty();
  plan.depth = depthConvention();
  if (!how.empty())
    plan.note(Text::verbatim(how));
  else if (d.type() == CV_32FC1)
    plan.note("depth images are 32-bit float: read as metres");
  std::optional<double> fileScale;
  planRig(plan, context, w, h, cw, ch, knownCameras(plan, w, h, cw, ch), fileScale);
  if (fileScale && plan.depth.coding == DepthCoding::Linear) plan.depth.metresPerUnit = *fileScale;
  plan.radialDistance = context.options.radialDistance;
}

io::Frame ImageFramesImporter::loadFrame(const ImportPlan& plan, int i) const {
  const ImportFrameSource& s = plan.frames[static_cast<size_t>(i)];
  const cv::Size grid(plan.info.rig.tof.width(), plan.info.rig.tof.height());
  io::Frame f;
  f.tofTimestampNs = s.tofTimestampNs;
  checkStillSized(s.depth, "depth", grid);
  f.depth = depthInMetres(plan, s.depth);
  if (plan.info.hasAmplitude) {
    if (s.amplitude.empty()) throw BadInputError(s.depth, "has no amplitude image, the first frame had one");
    checkStillSized(s.amplitude, "amplitude", grid);
    f.amplitude = readGrey16(plan, s.amplitude, "amplitude");
  }
  if (plan.info.hasConfidence) {
    if (s.confidence.empty()) throw BadInputError(s.depth, "has no confidence image, the first frame had one");
    checkStillSized(s.confidence, "confidence", grid);
    f.confidence = readGrey16(plan, s.confidence, "confidence");
  }
  if (!plan.info.rig.colour.empty()) {
    const CameraModel& cam = plan.info.rig.colour[0].camera;
    if (s.colour.empty()) throw BadInputError(s.depth, "has no colour image, the first frame had one");
    checkStillSized(s.colour, "colour", cv::Size(cam.width(), cam.height()));
    cv::Mat c = readColour(s.colour);
    if (c.cols != cam.width() || c.rows != cam.height())
      throw BadInputError(s.colour, "colour image is " + std::to_string(c.cols) + "x" + std::to_string(c.rows) +
                                        ", the first frame's is " + std::to_string(cam.width()) + "x" +
                                        std::to_string(cam.height()) + ": mismatched image sizes within one recording");
    f.colour.push_back(c);
    f.colourTimestampNs.push_back(s.colourTimestampNs);
  }
  if (plan.info.hasGroundTruth) {
    if (s.labels.empty()) throw BadInputError(s.depth, "has no label image, the first frame had one");
    checkStillSized(s.labels, "label", grid);
    const cv::Mat m = readLabelImage(s.labels, nullptr);
    checkOnDepthGrid(plan, m, s.labels, "label image");
    f.groundTruth = labelsAsClasses(plan, m, s.labels);
  }
  return f;
}

}  // namespace tof::importers

#include "core/io/image_io.h"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "core/error/errors.h"
#include "core/io/atomic_file.h"

namespace tof {

std::string describeImageType(int type) {
  const int depth = CV_MAT_DEPTH(type), channels = CV_MAT_CN(type);
  std::string d;
  switch (depth) {
    case CV_8U: d = "8-bit unsigned"; break;
    case CV_8S: d = "8-bit signed"; break;
    case CV_16U: d = "16-bit unsigned"; break;
    case CV_16S: d = "16-bit signed"; break;
    case CV_32S: d = "32-bit integer"; break;
    case CV_32F: d = "32-bit float"; break;
    case CV_64F: d = "64-bit float"; break;
    default: d = "unknown depth";
  }
  return d + ", " + std::to_string(channels) + (channels == 1 ? " channel" : " channels");
}

cv::Mat readImageChecked(const std::string& path, const ImageExpectation& expect) {
  if (!std::filesystem::is_regular_file(path)) throw FileNotFoundError(path, expect.role + " image not found");
  // imread cannot say why it failed; decoding from memory lets us tell "missing" from "corrupt".
  const std::string bytes = readFileBytes(path);
  std::vector<unsigned char> buf(bytes.begin(), bytes.end());
  cv::Mat img;
  try {
    img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty()) throw BadInputError(path, expect.role + " image is corrupt or not a readable image");
  if (expect.width > 0 && (img.cols != expect.width || img.rows != expect.height))
    throw BadInputError(path, expect.role + " image is " + std::to_string(img.cols) + "x" +
                                  std::to_string(img.rows) + ", expected " + std::to_string(expect.width) +
                                  "x" + std::to_string(expect.height));
  if (expect.type >= 0 && img.type() != expect.type)
    throw BadInputError(path, expect.role + " image is " + describeImageType(img.type()) + ", expected " +
                                  describeImageType(expect.type));
  return img;
}

cv::Mat depthToMillimetres(const cv::Mat& depth) {
  cv::Mat mm(depth.size(), CV_16UC1);
  for (int y = 0; y < depth.rows; ++y) {
    const float* in = depth.ptr<float>(y);
    auto* out = mm.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const double v = std::round(static_cast<double>(in[x]) * 1000.0);
      out[x] = (std::isfinite(in[x]) && v >= 1 && v <= 65535) ? static_cast<std::uint16_t>(v) : 0;
    }
  }
  return mm;
}

void writeImageAtomic(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw InvalidArgumentError("refusing to write an empty image to " + path);
  std::vector<unsigned char> buf;
  const std::string ext = std::filesystem::path(path).extension().string();
  bool ok = false;
  try {
    ok = cv::imencode(ext, image, buf);
  } catch (const cv::Exception& e) {
    throw WriteError(path, std::string("cannot encode image: ") + e.what());
  }
  if (!ok) throw WriteError(path, "cannot encode a " + describeImageType(image.type()) + " image as " + ext);
  writeFileAtomic(path, buf);
}

}  // namespace tof

#include "core/exporters/cloud_export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"

namespace tof::exporters {
namespace {

// PLY and PCD field names: letters, digits and '_' only.
std::string fieldName(const std::string& name) {
  std::string s = "p_";
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return s;
}

template <class T>
void put(std::vector<unsigned char>& out, T v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

void checkGrid(const cv::Mat& m, const cv::Mat& points, int type, const char* what) {
  if (m.empty()) return;
  if (m.size() != points.size() || (type >= 0 && m.type() != type))
    throw InvalidArgumentError(std::string("the ") + what + " does not match the cloud's " + std::to_string(points.cols) +
                               "x" + std::to_string(points.rows) + " grid");
}

}  // namespace

CloudFormat cloudFormatOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext == ".ply") return CloudFormat::Ply;
  if (ext == ".pcd") return CloudFormat::Pcd;
  throw InvalidArgumentError(path + ": a cloud is written as .ply or .pcd, not \"" + ext + "\"");
}

long writeCloud(const std::string& path, const CloudFields& f) {
  const CloudFormat format = cloudFormatOf(path);
  if (f.points.empty() || f.points.type() != CV_32FC3) throw InvalidArgumentError("a cloud needs CV_32FC3 points");
  checkGrid(f.colour, f.points, CV_8UC3, "colour image");
  checkGrid(f.labels, f.points, CV_16UC1, "label image");
  checkGrid(f.posterior, f.points, -1, "posterior");
  const int C = f.posterior.empty() ? 0 : f.posterior.channels();
  if (C && (f.posterior.depth() != CV_32F || static_cast<int>(f.classNames.size()) != C))
    throw InvalidArgumentError("the posterior needs float channels and one class name per channel");
  std::vector<std::string> names;
  for (const auto& n : f.classNames) names.push_back(fieldName(n));

  const int W = f.points.cols, H = f.points.rows;
  long valid = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) valid += std::isfinite(f.points.at<cv::Vec3f>(v, u)[2]) ? 1 : 0;

  std::ostringstream h;
  if (format == CloudFormat::Ply) {
    h << "ply\nformat binary_little_endian 1.0\ncomment written by ToF Workbench\nelement vertex " << valid << "\n"
      << "property float x\nproperty float y\nproperty float z\n";
    if (!f.colour.empty()) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (!f.labels.empty()) h << "property ushort label\n";
    for (const auto& n : names) h << "property float " << n << "\n";
    h << "end_header\n";
  } else {
    h << "# .PCD v0.7 - Point Cloud Data file format (written by ToF Workbench)\nVERSION 0.7\nFIELDS x y z";
    if (!f.colour.empty()) h << " rgb";
    if (!f.labels.empty()) h << " label";
    for (const auto& n : names) h << " " << n;
    h << "\nSIZE 4 4 4" << (f.colour.empty() ? "" : " 4") << (f.labels.empty() ? "" : " 4");
    for (int c = 0; c < C; ++c) h << " 4";
    h << "\nTYPE F F F" << (f.colour.empty() ? "" : " F") << (f.labels.empty() ? "" : " U");
    for (int c = 0; c < C; ++c) h << " F";
    h << "\nCOUNT 1 1 1" << (f.colour.empty() ? "" : " 1") << (f.labels.empty() ? "" : " 1");
    for (int c = 0; c < C; ++c) h << " 1";
    h << "\nWIDTH " << W << "\nHEIGHT " << H << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << static_cast<long>(W) * H
      << "\nDATA binary\n";
  }
  const std::string header = h.str();
  std::vector<unsigned char> out(header.begin(), header.end());
  const size_t perPoint = 12 + (f.colour.empty() ? 0 : (format == CloudFormat::Ply ? 3 : 4)) +
                          (f.labels.empty() ? 0 : (format == CloudFormat::Ply ? 2 : 4)) + 4 * static_cast<size_t>(C);
  out.reserve(out.size() + perPoint * static_cast<size_t>(format == CloudFormat::Ply ? valid : static_cast<long>(W) * H));
  for (int v = 0; v < H; ++v) {
    const auto* pp = f.points.ptr<cv::Vec3f>(v);
    const float* post = C ? f.posterior.ptr<float>(v) : nullptr;
    for (int u = 0; u < W; ++u) {
      const bool ok = std::isfinite(pp[u][2]);
      if (!ok && format == CloudFormat::Ply) continue;
      put(out, ok ? pp[u][0] : NAN);
      put(out, ok ? pp[u][1] : NAN);
      put(out, ok ? pp[u][2] : NAN);
      if (!f.colour.empty()) {
        const cv::Vec3b c = f.colour.at<cv::Vec3b>(v, u);  // BGR
        if (format == CloudFormat::Ply) {
          put(out, c[2]);
          put(out, c[1]);
          put(out, c[0]);
        } else {
          const std::uint32_t packed = (static_cast<std::uint32_t>(c[2]) << 16) | (static_cast<std::uint32_t>(c[1]) << 8) | c[0];
          float asFloat;
          std::memcpy(&asFloat, &packed, 4);
          put(out, asFloat);
        }
      }
      if (!f.labels.empty()) {
        const std::uint16_t l = f.labels.at<std::uint16_t>(v, u);
        if (format == CloudFormat::Ply)
          put(out, l);
        else
          put(out, static_cast<std::uint32_t>(l));
      }
      for (int c = 0; c < C; ++c) put(out, ok ? post[u * C + c] : NAN);
    }
  }
  serial::writeFileAtomic(path, out);
  return valid;
}

}  // namespace tof::exporters

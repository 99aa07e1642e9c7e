// core's own PCD reader (importers/detail/pcd_frames.cpp, which replaced PCL's PCDReader so that
// libpcl_io is not loaded at every start) against PCL itself: organized clouds written by PCL's
// PCDWriter as ascii, binary and binary_compressed, with rgb, rgba and intensity fields and a
// padding field, read to the same points, depth, colour and amplitude as through PCL's reader;
// and every PCD file in ../shared/data read as PCL reads it.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "core/error/errors.h"
#include "core/importers/detail/pcd_frames.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

/// Points, depth, colour and amplitude from PCL's reader, converted as core did before.
importers::PcdFrame throughPcl(const std::string& path) {
  pcl::PCLPointCloud2 c;
  pcl::PCDReader reader;
  EXPECT_EQ(reader.read(path, c), 0) << path;
  const auto field = [&](const char* n) -> const pcl::PCLPointField* {
    for (const auto& f : c.fields)
      if (f.name == n) return &f;
    return nullptr;
  };
  const auto value = [](const std::uint8_t* p, const pcl::PCLPointField& f) -> float {
    float v = NAN;
    if (f.datatype == pcl::PCLPointField::FLOAT32) std::memcpy(&v, p + f.offset, 4);
    if (f.datatype == pcl::PCLPointField::UINT16) {
      std::uint16_t u;
      std::memcpy(&u, p + f.offset, 2);
      v = u;
    }
    if (f.datatype == pcl::PCLPointField::UINT8) v = p[f.offset];
    return v;
  };
  const auto *fx = field("x"), *fy = field("y"), *fz = field("z");
  const pcl::PCLPointField* rgb = field("rgb") ? field("rgb") : field("rgba");
  const pcl::PCLPointField* in = field("intensity");
  const int W = static_cast<int>(c.width), H = static_cast<int>(c.height);
  importers::PcdFrame out;
  out.points.create(H, W, CV_32FC3);
  out.depth.create(H, W, CV_32FC1);
  if (rgb) out.colour.create(H, W, CV_8UC3);
  cv::Mat inten(H, W, CV_32FC1);
  float top = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::uint8_t* p = c.data.data() + static_cast<size_t>(v) * c.row_step + static_cast<size_t>(u) * c.point_step;
      const float x = value(p, *fx), y = value(p, *fy), z = value(p, *fz);
      const bool ok = std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && z > 0;
      out.points.at<cv::Vec3f>(v, u) = ok ? cv::Vec3f(x, y, z) : cv::Vec3f(NAN, NAN, NAN);
      out.depth.at<float>(v, u) = ok ? z : NAN;
      if (rgb) {
        std::uint32_t packed;
        std::memcpy(&packed, p + rgb->offset, 4);
        out.colour.at<cv::Vec3b>(v, u) = cv::Vec3b(packed & 0xff, (packed >> 8) & 0xff, (packed >> 16) & 0xff);
      }
      if (in) {
        inten.at<float>(v, u) = value(p, *in);
        if (std::isfinite(inten.at<float>(v, u))) top = std::max(top, inten.at<float>(v, u));
      }
    }
  if (in) {
    const float scale = top <= 1.0f ? 65535.0f : 1.0f;
    out.amplitude.create(H, W, CV_16UC1);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const float a = inten.at<float>(v, u) * scale;
        out.amplitude.at<std::uint16_t>(v, u) = std::isfinite(a) ? static_cast<std::uint16_t>(std::clamp(a, 0.0f, 65535.0f) + 0.5f) : 0;
      }
  }
  return out;
}

bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() != b.empty() || a.type() != b.type() || a.size() != b.size()) return false;
  return a.empty() || std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

void expectAsPcl(const std::string& path) {
  SCOPED_TRACE(path);
  const importers::PcdFrame ours = importers::loadPcdFrame(path), theirs = throughPcl(path);
  EXPECT_TRUE(sameBytes(ours.points, theirs.points));
  EXPECT_TRUE(sameBytes(ours.depth, theirs.depth));
  EXPECT_TRUE(sameBytes(ours.colour, theirs.colour));
  EXPECT_TRUE(sameBytes(ours.amplitude, theirs.amplitude));
}

template <typename Point>
pcl::PointCloud<Point> organized(int w, int h, unsigned seed) {
  pcl::PointCloud<Point> c(static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(-1, 1);
  for (auto& p : c) {
    p.x = d(rng), p.y = d(rng), p.z = 1.5f + d(rng);
    if (rng() % 10 == 0) p.x = p.y = p.z = NAN;  // invalid points, as sensors write them
  }
  c.is_dense = false;
  return c;
}

TEST(PcdReader, CloudsPclWritesReadAsPclReadsThem) {
  test::TempDir dir;
  pcl::PCDWriter w;
  std::mt19937 rng(3);
  auto rgb = organized<pcl::PointXYZRGB>(33, 21, 1);
  for (auto& p : rgb) p.r = static_cast<std::uint8_t>(rng()), p.g = static_cast<std::uint8_t>(rng()), p.b = static_cast<std::uint8_t>(rng());
  auto rgba = organized<pcl::PointXYZRGBA>(33, 21, 2);
  for (auto& p : rgba) p.rgba = static_cast<std::uint32_t>(rng());
  auto xyzi = organized<pcl::PointXYZI>(33, 21, 3);
  for (auto& p : xyzi) p.intensity = static_cast<float>(rng() % 1000) / 999.0f;
  auto bright = organized<pcl::PointXYZI>(33, 21, 4);
  for (auto& p : bright) p.intensity = static_cast<float>(rng() % 5000);
  const auto xyz = organized<pcl::PointXYZ>(33, 21, 5);  // PCL 1.13 writes FIELDS x y z (no padding field; see below)
  for (const char* mode : {"ascii", "binary", "binary_compressed"}) {
    const std::string m = mode;
    const auto write = [&](const std::string& name, const auto& cloud) {
      const std::string path = dir.str(m + "_" + name + ".pcd");
      if (m == "ascii") w.writeASCII(path, cloud);
      if (m == "binary") w.writeBinary(path, cloud);
      if (m == "binary_compressed") w.writeBinaryCompressed(path, cloud);
      return path;
    };
    expectAsPcl(write("rgb", rgb));
    expectAsPcl(write("rgba", rgba));
    expectAsPcl(write("xyzi", xyzi));
    expectAsPcl(write("bright", bright));
    expectAsPcl(write("xyz", xyz));
  }
}

TEST(PcdReader, SharedDataCloudsReadAsPclReadsThem) {
  const std::string root = test::sharedDataDir();
  if (root.empty()) GTEST_SKIP() << "needs ../shared/data (absent here)";
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file() || e.path().extension() != ".pcd") continue;
    if (importers::checkPcd(e.path().string()).height <= 1) continue;  // unorganized: not a frame
    expectAsPcl(e.path().string());
    ++n;
  }
  EXPECT_GT(n, 0);
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary).write(text.data(), static_cast<std::streamsize>(text.size()));
}

/// checkPcd refuses `path`, naming it and saying `says`.
void expectRefused(const std::string& path, const std::string& says) {
  SCOPED_TRACE(path);
  try {
    const importers::PcdHeader h = importers::checkPcd(path);
    ADD_FAILURE() << "accepted: " << h.points << " points of " << h.pointBytes << " bytes";
  } catch (const BadInputError& e) {
    EXPECT_EQ(e.where(), path);
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

// Review finding 2: sizes from the header (COUNT, WIDTH x HEIGHT x the point's bytes) overflowed,
// so that the truncation checks passed and the reader read past its buffer.
// A padding field "_" (as PCL's older writers and pcl::PCLPointCloud2 with gaps put in binary
// data): skipped by its size, the fields after it read at their offsets.
TEST(PcdReader, PaddingFieldIsSkippedAndTheFieldsAfterItRead) {
  test::TempDir dir;
  std::string body;
  for (int i = 0; i < 6; ++i) {
    const float x = 0.1f * i, y = -0.2f * i, z = 1.0f + 0.01f * i, pad = 12345.0f, intensity = 100.0f + i;
    for (float v : {x, y, z, pad, intensity}) body.append(reinterpret_cast<const char*>(&v), 4);
  }
  writeText(dir.str("pad.pcd"), "VERSION 0.7\nFIELDS x y z _ intensity\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n"
                                 "WIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA binary\n" + body);
  const importers::PcdFrame f = importers::loadPcdFrame(dir.str("pad.pcd"));
  ASSERT_EQ(f.depth.size(), cv::Size(3, 2));
  for (int i = 0; i < 6; ++i) {
    EXPECT_FLOAT_EQ(f.depth.at<float>(i / 3, i % 3), 1.0f + 0.01f * i);
    EXPECT_FLOAT_EQ(f.points.at<cv::Vec3f>(i / 3, i % 3)[0], 0.1f * i);
    EXPECT_EQ(f.amplitude.at<std::uint16_t>(i / 3, i % 3), 100 + i);
  }
}

TEST(PcdReader, HeaderSizesThatOverflowAreRefusedNamingTheFile) {
  test::TempDir dir;
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n";
  // 65536 x 65536 points of 2^32 bytes: 2^64 bytes, 0 in 64 bits
  writeText(dir.str("count.pcd"), head + "COUNT 1 1 1073741822\nWIDTH 65536\nHEIGHT 65536\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                         "POINTS 4294967296\nDATA binary\n");
  expectRefused(dir.str("count.pcd"), "COUNT 1073741822");
  // (2^31 - 1)^2 points of 12 bytes: negative in 64 bits
  writeText(dir.str("points.pcd"), head + "COUNT 1 1 1\nWIDTH 2147483647\nHEIGHT 2147483647\nPOINTS 4611686014132420609\n"
                                          "DATA binary\n" + std::string(48, '\0'));
  expectRefused(dir.str("points.pcd"), "truncated");
  // 2^32 points of 12 bytes compressed: the block's 32-bit size would say 0
  writeText(dir.str("compressed.pcd"), head + "COUNT 1 1 1\nWIDTH 65536\nHEIGHT 65536\nPOINTS 4294967296\n"
                                              "DATA binary_compressed\n" + std::string(8, '\0'));
  expectRefused(dir.str("compressed.pcd"), "4 GiB");
  // four lines of three numbers cannot hold four points of 16002 values each
  writeText(dir.str("ascii.pcd"), head + "COUNT 1 1 16000\nWIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n"
                                         "1 2 3\n1 2 3\n1 2 3\n1 2 3\n");
  expectRefused(dir.str("ascii.pcd"), "truncated");
  // a point of more than 64 KiB
  writeText(dir.str("wide.pcd"), head + "COUNT 1 1 60000\nWIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA binary\n");
  expectRefused(dir.str("wide.pcd"), "a point of more than 65536 bytes");
}

}  // namespace
}  // namespace tof

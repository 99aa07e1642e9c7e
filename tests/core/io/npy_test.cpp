// NumPy .npy files: what we write is what NumPy's format says (header, alignment), reads back
// exactly, and broken files are named and explained.
#include "core/io/npy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

TEST(Npy, RoundTripAndHeaderAsNumPyWritesIt) {
  test::TempDir dir;
  cv::Mat m(3, 4, CV_32FC1);
  for (int i = 0; i < 12; ++i) m.at<float>(i / 4, i % 4) = 0.5f * i - 1;
  io::writeNpy(dir.str("m.npy"), m);
  const std::string bytes = test::fileBytes(dir.path() / "m.npy");
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_NE(bytes.find("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }"), std::string::npos);
  EXPECT_EQ((bytes.size() - 12 * 4) % 64, 0u);  // the data starts on a 64-byte boundary
  EXPECT_EQ(cv::norm(io::readNpyFloatMatrix(dir.str("m.npy")), m, cv::NORM_INF), 0.0);
  const std::vector<std::int32_t> v = {3, -1, 7};
  io::writeNpy(dir.str("v.npy"), v);
  EXPECT_NE(test::fileBytes(dir.path() / "v.npy").find("'shape': (3, )"), std::string::npos);
  EXPECT_EQ(io::readNpyIntVector(dir.str("v.npy")), v);
}

TEST(Npy, BrokenFilesAreNamed) {
  test::TempDir dir;
  cv::Mat m(100, 10, CV_32FC1, cv::Scalar(1));
  io::writeNpy(dir.str("m.npy"), m);
  const std::string bytes = test::fileBytes(dir.path() / "m.npy");
  std::ofstream(dir.str("short.npy"), std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  try {
    io::readNpyFloatMatrix(dir.str("short.npy"));
    FAIL();
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("short.npy"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
  io::writeNpy(dir.str("ints.npy"), std::vector<std::int32_t>{1, 2});
  EXPECT_THROW(io::readNpyFloatMatrix(dir.str("ints.npy")), BadInputError);
  std::ofstream(dir.str("text.npy")) << "hello";
  EXPECT_THROW(io::readNpyFloatMatrix(dir.str("text.npy")), BadInputError);
}

}  // namespace
}  // namespace tof

namespace tof {
namespace {

// A .npy file byte by byte as numpy.save (format 1.0) writes it: magic, version, header length,
// the header dict padded with spaces to a multiple of 64 bytes and ending in '\n', then the data.
std::string npyAsNumpyWritesIt(const std::string& descr, const std::string& shape, const std::string& data,
                               bool fortran = false) {
  std::string h =
      "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': " + shape + ", }";
  h.append(64 - (10 + h.size() + 1) % 64, ' ');
  h.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(h.size() & 0xff));
  out.push_back(static_cast<char>(h.size() >> 8));
  return out + h + data;
}

template <class T>
std::string rawBytes(const std::vector<T>& v, bool bigEndian = false) {
  std::string s(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  if (bigEndian)
    for (size_t i = 0; i < v.size(); ++i) std::reverse(&s[i * sizeof(T)], &s[i * sizeof(T)] + sizeof(T));
  return s;
}

void writeBytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

std::string readError(const std::string& path) {
  try {
    io::readNpyImage(path);
  } catch (const BadInputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return {};
}

// Every dtype the importers take, in the shapes numpy gives images: H x W and H x W x 1, both
// byte orders, C and Fortran order. numpy 1.24 writes the same headers (checked byte for byte).
TEST(NpyImage, ReadsTheDtypesAndShapesNumpyWrites) {
  test::TempDir dir;
  // 2 x 3, values 0..5 in C order.
  writeBytes(dir.str("f4.npy"), npyAsNumpyWritesIt("<f4", "(2, 3, 1)", rawBytes<float>({0.5f, 1, 2, 3, 4, 5.25f})));
  writeBytes(dir.str("f8.npy"), npyAsNumpyWritesIt("<f8", "(2, 3)", rawBytes<double>({0, 1, 2, 3, 4, 5})));
  writeBytes(dir.str("u2.npy"), npyAsNumpyWritesIt("<u2", "(2, 3)", rawBytes<std::uint16_t>({0, 1, 2, 3, 4, 65535})));
  writeBytes(dir.str("u1.npy"), npyAsNumpyWritesIt("|u1", "(2, 3)", std::string("\x00\x01\x02\x03\x04\xff", 6)));
  writeBytes(dir.str("b1.npy"), npyAsNumpyWritesIt("|b1", "(2, 3)", std::string("\x00\x01\x00\x01\x01\x00", 6)));
  writeBytes(dir.str("i4.npy"), npyAsNumpyWritesIt("<i4", "(2, 3)", rawBytes<std::int32_t>({0, 1, 2, 3, 4, -5})));
  writeBytes(dir.str("i8.npy"), npyAsNumpyWritesIt("<i8", "(2, 3, 1)", rawBytes<std::int64_t>({0, 1, 2, 3, 4, 21})));
  writeBytes(dir.str("be.npy"), npyAsNumpyWritesIt(">f4", "(2, 3)", rawBytes<float>({0, 1, 2, 3, 4, 5}, true)));
  // np.asfortranarray: column after column.
  writeBytes(dir.str("fo.npy"), npyAsNumpyWritesIt("<u2", "(2, 3)", rawBytes<std::uint16_t>({0, 3, 1, 4, 2, 5}), true));
  for (const auto& [name, type] : std::vector<std::pair<std::string, int>>{{"f4", CV_32FC1},
                                                                           {"f8", CV_64FC1},
                                                                           {"u2", CV_16UC1},
                                                                           {"u1", CV_8UC1},
                                                                           {"b1", CV_8UC1},
                                                                           {"i4", CV_32SC1},
                                                                           {"i8", CV_32SC1},
                                                                           {"be", CV_32FC1},
                                                                           {"fo", CV_16UC1}}) {
    SCOPED_TRACE(name);
    const cv::Mat m = io::readNpyImage(dir.str(name + ".npy"));
    ASSERT_EQ(m.type(), type);
    ASSERT_EQ(m.rows, 2);
    ASSERT_EQ(m.cols, 3);
    cv::Mat d;
    m.convertTo(d, CV_64F);
    if (name == "b1") {
      EXPECT_EQ(d.at<double>(0, 1), 1.0);
      EXPECT_EQ(d.at<double>(1, 2), 0.0);
      continue;
    }
    EXPECT_EQ(d.at<double>(0, 2), 2.0);
    EXPECT_EQ(d.at<double>(1, 0), 3.0);
  }
  EXPECT_FLOAT_EQ(io::readNpyImage(dir.str("f4.npy")).at<float>(1, 2), 5.25f);
  EXPECT_EQ(io::readNpyImage(dir.str("u2.npy")).at<std::uint16_t>(1, 2), 65535);
  EXPECT_EQ(io::readNpyImage(dir.str("u1.npy")).at<std::uint8_t>(1, 2), 255);
  EXPECT_EQ(io::readNpyImage(dir.str("i4.npy")).at<std::int32_t>(1, 2), -5);
  EXPECT_EQ(io::readNpyImage(dir.str("i8.npy")).at<std::int32_t>(1, 2), 21);
}

TEST(NpyImage, WrongDtypeShapeOrSizeIsNamed) {
  test::TempDir dir;
  struct Case {
    std::string file, bytes, expect;
  };
  const std::vector<Case> cases = {
      {"rgb.npy", npyAsNumpyWritesIt("|u1", "(2, 3, 3)", std::string(18, '\1')), "shape (2, 3, 3)"},
      {"vector.npy", npyAsNumpyWritesIt("<f4", "(6,)", rawBytes<float>({0, 1, 2, 3, 4, 5})), "shape (6,)"},
      {"stack.npy", npyAsNumpyWritesIt("<f4", "(1, 2, 3, 1)", rawBytes<float>({0, 1, 2, 3, 4, 5})),
       "expected an image"},
      {"complex.npy", npyAsNumpyWritesIt("<c8", "(1, 1)", std::string(8, '\0')), "complex64"},
      {"u4.npy", npyAsNumpyWritesIt("<u4", "(1, 2)", std::string(8, '\0')), "uint32"},
      {"half.npy", npyAsNumpyWritesIt("<f2", "(1, 2)", std::string(4, '\0')), "float16"},
      {"strings.npy", npyAsNumpyWritesIt("<U3", "(1, 1)", std::string(12, '\0')), "'<U3'"},
      {"short.npy", npyAsNumpyWritesIt("<f4", "(480, 640)", std::string(1000, '\0')), "truncated"},
      {"big.npy", npyAsNumpyWritesIt("<i8", "(1, 1)", rawBytes<std::int64_t>({1LL << 40})), "outside int32"},
      {"empty.npy", npyAsNumpyWritesIt("<f4", "(0, 640)", ""), "not an image size"},
  };
  for (const auto& c : cases) {
    writeBytes(dir.str(c.file), c.bytes);
    const std::string msg = readError(dir.str(c.file));
    EXPECT_NE(msg.find(c.file), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
  }
}

// Real data: ../shared/data/kinect2_tof_frame_npy/depth_0.npy (float32 424x512x1, metres) and
// ir_0.npy (uint16 424x512x1); the README gives 91.5 % valid depth up to 1.49 m and an IR
// median of 22478 (numpy, non-zero values).
TEST(NpyImage, Kinect2DepthAndIrAsTheReadmeDescribes) {
  std::string depthPath, irPath;
  TOF_REQUIRE_SHARED_DATA("kinect2_tof_frame_npy/depth_0.npy", depthPath);
  TOF_REQUIRE_SHARED_DATA("kinect2_tof_frame_npy/ir_0.npy", irPath);
  const cv::Mat depth = io::readNpyImage(depthPath), ir = io::readNpyImage(irPath);
  ASSERT_EQ(depth.type(), CV_32FC1);
  ASSERT_EQ(ir.type(), CV_16UC1);
  EXPECT_EQ(depth.size(), cv::Size(512, 424));
  EXPECT_EQ(ir.size(), cv::Size(512, 424));
  double lo = 0, hi = 0;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_EQ(lo, 0.0);  // 0 = invalid
  EXPECT_NEAR(hi, 1.49, 0.005);
  EXPECT_NEAR(cv::countNonZero(depth > 0) / static_cast<double>(depth.total()), 0.915, 0.001);
  std::vector<std::uint16_t> v;  // the README's median is of the non-zero values (numpy: 22478.0)
  for (auto it = ir.begin<std::uint16_t>(); it != ir.end<std::uint16_t>(); ++it)
    if (*it) v.push_back(*it);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  EXPECT_NEAR(v[v.size() / 2], 22478, 1);
}

}  // namespace
}  // namespace tof

namespace tof {
namespace {

// Review finding 16: the shape's numbers were read without their sign ((-5, 4) read as (5, 4)),
// and a number beyond a long escaped as std::out_of_range instead of naming the file.
TEST(NpyImage, NegativeAndOutOfRangeShapesAreRefusedNamingTheFile) {
  test::TempDir dir;
  const std::string data(5 * 4 * 4, '\0');
  const std::pair<const char*, const char*> cases[] = {
      {"negative.npy", "(-5, 4)"}, {"negative2.npy", "(5, -4)"}, {"huge.npy", "(99999999999999999999, 4)"}};
  for (const auto& [name, shape] : cases) {
    SCOPED_TRACE(name);
    const std::string path = dir.str(name);
    writeBytes(path, npyAsNumpyWritesIt("<f4", shape, data));
    for (int reader = 0; reader < 2; ++reader) {
      try {
        if (reader == 0) io::readNpyImage(path);
        if (reader == 1) io::readNpyFloatMatrix(path);
        ADD_FAILURE() << "read with shape " << shape;
      } catch (const BadInputError& e) {
        EXPECT_EQ(e.where(), path);
        EXPECT_NE(std::string(e.what()).find("dimension"), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "escaped: " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace tof

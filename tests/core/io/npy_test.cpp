// NumPy .npy files: what we write is what NumPy's format says (header, alignment), reads back
// exactly, and broken files are named and explained.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/npy.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

TEST(Npy, RoundTripAndHeaderAsNumPyWritesIt) {
  test::TempDir dir;
  cv::Mat m(3, 4, CV_32FC1);
  for (int i = 0; i < 12; ++i) m.at<float>(i / 4, i % 4) = 0.5f * i - 1;
  writeNpy(dir.str("m.npy"), m);
  const std::string bytes = test::fileBytes(dir.path() / "m.npy");
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_NE(bytes.find("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }"), std::string::npos);
  EXPECT_EQ((bytes.size() - 12 * 4) % 64, 0u);  // the data starts on a 64-byte boundary
  EXPECT_EQ(cv::norm(readNpyFloatMatrix(dir.str("m.npy")), m, cv::NORM_INF), 0.0);
  const std::vector<std::int32_t> v = {3, -1, 7};
  writeNpy(dir.str("v.npy"), v);
  EXPECT_NE(test::fileBytes(dir.path() / "v.npy").find("'shape': (3, )"), std::string::npos);
  EXPECT_EQ(readNpyIntVector(dir.str("v.npy")), v);
}

TEST(Npy, BrokenFilesAreNamed) {
  test::TempDir dir;
  cv::Mat m(100, 10, CV_32FC1, cv::Scalar(1));
  writeNpy(dir.str("m.npy"), m);
  const std::string bytes = test::fileBytes(dir.path() / "m.npy");
  std::ofstream(dir.str("short.npy"), std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  try {
    readNpyFloatMatrix(dir.str("short.npy"));
    FAIL();
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("short.npy"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
  writeNpy(dir.str("ints.npy"), std::vector<std::int32_t>{1, 2});
  EXPECT_THROW(readNpyFloatMatrix(dir.str("ints.npy")), BadInputError);
  std::ofstream(dir.str("text.npy")) << "hello";
  EXPECT_THROW(readNpyFloatMatrix(dir.str("text.npy")), BadInputError);
}

}  // namespace
}  // namespace tof

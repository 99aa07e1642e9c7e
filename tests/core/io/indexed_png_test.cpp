// Indexed (palette) PNG label images: exact indices and palette survive a round trip, files
// that are not label images or are damaged are refused by name.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error/errors.h"
#include "core/io/indexed_png.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

TEST(IndexedPng, RoundTripsIndicesAndPaletteAndOpenCvSeesTheColours) {
  test::TempDir dir;
  cv::Mat labels(37, 53, CV_16UC1);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) labels.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>((x * 7 + y) % 9);
  labels::ClassTable t;
  for (int i = 1; i < 9; ++i) t.add({static_cast<std::uint16_t>(i), "c" + std::to_string(i), {static_cast<std::uint8_t>(30 * i), 7, 200}});
  const std::vector<labels::Rgb> palette = io::paletteOf(t);
  ASSERT_EQ(palette.size(), 9u);
  io::writeIndexedPng(dir.str("l.png"), labels, palette);
  const io::IndexedImage back = io::readIndexedPng(dir.str("l.png"));
  cv::Mat expected;
  labels.convertTo(expected, CV_8UC1);
  EXPECT_EQ(cv::countNonZero(back.indices != expected), 0);
  EXPECT_EQ(back.palette, palette);
  // Any image viewer (here OpenCV) shows the class colours.
  const cv::Mat bgr = cv::imread(dir.str("l.png"), cv::IMREAD_COLOR);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(200, 7, 210));  // label 7: r = 210
}

TEST(IndexedPng, RefusesWhatIsNotALabelImage) {
  test::TempDir dir;
  cv::Mat big(4, 4, CV_16UC1, cv::Scalar(300));
  EXPECT_THROW(io::writeIndexedPng(dir.str("big.png"), big, {labels::Rgb{}}), InvalidArgumentError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "big.png"));
  cv::imwrite(dir.str("colour.png"), cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3)));
  try {
    io::readIndexedPng(dir.str("colour.png"));
    FAIL();
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("colour.png"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not an indexed"), std::string::npos) << e.what();
  }
  io::writeIndexedPng(dir.str("ok.png"), cv::Mat(64, 64, CV_8UC1, cv::Scalar(1)), {labels::Rgb{}, labels::Rgb{255, 0, 0}});
  const std::string bytes = test::fileBytes(dir.path() / "ok.png");
  std::ofstream(dir.str("cut.png"), std::ios::binary) << bytes.substr(0, bytes.size() - 20);
  EXPECT_THROW(io::readIndexedPng(dir.str("cut.png")), BadInputError);
  std::ofstream(dir.str("text.png")) << "hello";
  EXPECT_THROW(io::readIndexedPng(dir.str("text.png")), BadInputError);
}

}  // namespace
}  // namespace tof

#include "core/imaging/overlay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/imaging/colour_map.h"
#include "core/preprocess/preprocess.h"

namespace tof {
namespace {

// Class 1 red, painted at 0.6, predicted at 0.3; class 2 hidden (weights 0); class 7 unknown (black).
imaging::OverlayClassLook knownLooks(std::uint16_t id) {
  imaging::OverlayClassLook l;
  if (id == 1) l.colour = cv::Vec3b(0, 0, 255), l.painted = 0.6, l.predicted = 0.3;
  if (id == 7) l.painted = 0.5, l.predicted = 0.25;
  return l;
}

const cv::Vec3b keep(100, 150, 200), red6(40, 60, 233), red3(70, 105, 217), black5(50, 75, 100), black25(75, 113, 150);

TEST(LabelOverlay, BlendsPaintedOverPredictedWithEachClassLook) {
  cv::Mat picture(2, 4, CV_8UC3, cv::Scalar(100, 150, 200));
  const cv::Mat painted = (cv::Mat_<std::uint16_t>(2, 4) << 1, 0, 2, 7, 0, 0, 1, 0);
  const cv::Mat predicted = (cv::Mat_<std::uint16_t>(2, 4) << 2, 1, 1, 1, 0, 7, 2, 1);
  imaging::OverlayLooks looks(knownLooks);
  imaging::composeLabelOverlay(picture, painted, predicted, cv::Mat(), looks, cv::Rect(0, 0, 4, 2));
  // round((1 - w) v + w c): 0.4 * 200 + 0.6 * 255 = 233, 0.7 * 150 = 105, 0.75 * 150 + 0.5 = 113 ...
  const cv::Vec3b want[2][4] = {{red6, red3, keep, black5}, {keep, black25, red6, red3}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(picture.at<cv::Vec3b>(y, x), want[y][x]) << x << ", " << y;
}

TEST(LabelOverlay, DrawsOnlyInsideTheRegionAndTheLabelsWithoutAPrediction) {
  const cv::Mat painted = (cv::Mat_<std::uint16_t>(2, 4) << 1, 0, 2, 7, 0, 0, 1, 0);
  imaging::OverlayLooks looks(knownLooks);
  cv::Mat picture(2, 4, CV_8UC3, cv::Scalar(100, 150, 200));
  imaging::composeLabelOverlay(picture, painted, cv::Mat(), cv::Mat(), looks, cv::Rect(2, 0, 10, 10));  // clipped to the picture
  const cv::Vec3b want[2][4] = {{keep, keep, keep, black5}, {keep, keep, red6, keep}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(picture.at<cv::Vec3b>(y, x), want[y][x]) << x << ", " << y;
  const cv::Mat before = picture.clone();
  imaging::composeLabelOverlay(picture, painted, cv::Mat(), cv::Mat(), looks, cv::Rect(10, 10, 2, 2));  // outside: nothing
  EXPECT_EQ(cv::norm(picture, before, cv::NORM_INF), 0);
}

TEST(LabelOverlay, AColourImageTakesTheLabelsOfTheToFPixelEachPixelShows) {
  const cv::Mat painted = (cv::Mat_<std::uint16_t>(2, 4) << 1, 0, 2, 7, 0, 0, 1, 0);
  const cv::Mat predicted = (cv::Mat_<std::uint16_t>(2, 4) << 2, 1, 1, 1, 0, 7, 2, 1);
  imaging::OverlayLooks looks(knownLooks);
  cv::Mat colour(1, 4, CV_8UC3, cv::Scalar(100, 150, 200));
  // ToF (0, 0) painted 1; none; ToF (1, 1) predicted 7; an index past the grid shows nothing.
  const cv::Mat owners = (cv::Mat_<int>(1, 4) << 0, -1, 5, 8);
  imaging::composeLabelOverlay(colour, painted, predicted, owners, looks, cv::Rect(0, 0, 4, 1));
  EXPECT_EQ(colour.at<cv::Vec3b>(0, 0), red6);
  EXPECT_EQ(colour.at<cv::Vec3b>(0, 1), keep);
  EXPECT_EQ(colour.at<cv::Vec3b>(0, 2), black25);
  EXPECT_EQ(colour.at<cv::Vec3b>(0, 3), keep);
}

// The 3D view blended painted labels with its own loop (std::lround of the blend in double);
// the tables give the same bytes.
TEST(LabelOverlay, TablesGiveTheBytesOfTheBlendInDouble) {
  cv::RNG rng(7);
  cv::Mat picture(48, 64, CV_8UC3), painted(48, 64, CV_16UC1);
  rng.fill(picture, cv::RNG::UNIFORM, 0, 256);
  rng.fill(painted, cv::RNG::UNIFORM, 0, 6);
  const cv::Vec3b colours[6] = {{0, 0, 0}, {0, 0, 255}, {30, 200, 10}, {255, 255, 255}, {90, 17, 133}, {1, 2, 3}};
  const double weight[6] = {0, 0.35 * 0.8, 0.35, 0.7 * 0.55, 1.0, 0};
  imaging::OverlayLooks looks([&](std::uint16_t id) {
    imaging::OverlayClassLook l;
    l.colour = colours[id], l.painted = weight[id];
    return l;
  });
  cv::Mat got = picture.clone();
  imaging::composeLabelOverlay(got, painted, cv::Mat(), cv::Mat(), looks, cv::Rect(0, 0, 64, 48));
  for (int y = 0; y < picture.rows; ++y)
    for (int x = 0; x < picture.cols; ++x) {
      const std::uint16_t id = painted.at<std::uint16_t>(y, x);
      cv::Vec3b want = picture.at<cv::Vec3b>(y, x);
      if (weight[id] > 0)
        for (int k = 0; k < 3; ++k)
          want[k] = static_cast<unsigned char>(std::lround((1 - weight[id]) * want[k] + weight[id] * colours[id][k]));
      ASSERT_EQ(got.at<cv::Vec3b>(y, x), want) << x << ", " << y << " id " << id;
    }
}

TEST(LabelOverlay, WrongTypesOrSizesAreRefused) {
  imaging::OverlayLooks looks(knownLooks);
  cv::Mat picture(2, 4, CV_8UC3, cv::Scalar::all(0)), grey(2, 4, CV_8UC1, cv::Scalar(0));
  const cv::Mat painted(2, 4, CV_16UC1, cv::Scalar(1)), small(1, 4, CV_16UC1, cv::Scalar(1));
  const cv::Rect all(0, 0, 4, 2);
  EXPECT_THROW(imaging::composeLabelOverlay(grey, painted, cv::Mat(), cv::Mat(), looks, all), InvalidArgumentError);
  EXPECT_THROW(imaging::composeLabelOverlay(picture, cv::Mat(2, 4, CV_32SC1), cv::Mat(), cv::Mat(), looks, all), InvalidArgumentError);
  EXPECT_THROW(imaging::composeLabelOverlay(picture, small, cv::Mat(), cv::Mat(), looks, all), InvalidArgumentError);
  EXPECT_THROW(imaging::composeLabelOverlay(picture, painted, small, cv::Mat(), looks, all), InvalidArgumentError);
  EXPECT_THROW(imaging::composeLabelOverlay(picture, painted, cv::Mat(), cv::Mat(1, 4, CV_32SC1, cv::Scalar(0)), looks, all), InvalidArgumentError);
}

// A 2 x 2 posterior over three classes; (1, 0) unclassified.
cv::Mat knownPosterior() {
  cv::Mat posterior(2, 2, CV_32FC3);
  posterior.at<cv::Vec3f>(0, 0) = {0.7f, 0.2f, 0.1f};
  posterior.at<cv::Vec3f>(0, 1) = {0.4f, 0.4f, 0.2f};  // a tie
  posterior.at<cv::Vec3f>(1, 0) = {0, 0, 0};
  posterior.at<cv::Vec3f>(1, 1) = {0.2f, 0.5f, 0.3f};  // the largest after a smaller one
  return posterior;
}
const cv::Mat knownLabel = (cv::Mat_<std::uint16_t>(2, 2) << 1, 4, 0, 4);

TEST(ForestMaps, ClassProbabilityIsTheClassChannelWhereTheForestClassified) {
  const cv::Mat p = imaging::classProbabilityMap(knownPosterior(), knownLabel, 1);
  ASSERT_EQ(p.type(), CV_32FC1);
  ASSERT_EQ(p.size(), cv::Size(2, 2));
  EXPECT_FLOAT_EQ(p.at<float>(0, 0), 0.2f);
  EXPECT_FLOAT_EQ(p.at<float>(0, 1), 0.4f);
  EXPECT_TRUE(std::isnan(p.at<float>(1, 0)));
  EXPECT_FLOAT_EQ(p.at<float>(1, 1), 0.5f);
  EXPECT_FLOAT_EQ(imaging::classProbabilityMap(knownPosterior(), knownLabel, 2).at<float>(1, 1), 0.3f);
}

TEST(ForestMaps, MarginIsTheBestLessTheSecond) {
  const cv::Mat m = imaging::marginMap(knownPosterior(), knownLabel);
  ASSERT_EQ(m.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(m.at<float>(0, 0), 0.7f - 0.2f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 1), 0.0f);
  EXPECT_TRUE(std::isnan(m.at<float>(1, 0)));
  EXPECT_FLOAT_EQ(m.at<float>(1, 1), 0.5f - 0.3f);
}

// The margin as the 2D view computed it, pixel by pixel with branches.
TEST(ForestMaps, MarginGivesTheBytesOfTheLoopPerPixel) {
  cv::RNG rng(11);
  for (int classes : {1, 2, 3, 8, 17}) {
    cv::Mat posterior(13, 29, CV_32FC(classes)), label(13, 29, CV_16UC1);
    rng.fill(posterior, cv::RNG::UNIFORM, 0.0, 1.0);
    rng.fill(label, cv::RNG::UNIFORM, 0, 3);
    posterior.ptr<float>(2)[5 * classes] = NAN;  // a NaN is passed over, as it was
    const cv::Mat m = imaging::marginMap(posterior, label);
    for (int y = 0; y < label.rows; ++y)
      for (int x = 0; x < label.cols; ++x) {
        if (!label.at<std::uint16_t>(y, x)) {
          ASSERT_TRUE(std::isnan(m.at<float>(y, x)));
          continue;
        }
        const float* p = posterior.ptr<float>(y) + static_cast<size_t>(classes) * x;
        float a = 0, b = 0;
        for (int k = 0; k < classes; ++k)
          if (p[k] > a) b = a, a = p[k];
          else if (p[k] > b) b = p[k];
        ASSERT_EQ(m.at<float>(y, x), a - b) << classes << " classes, " << x << ", " << y;
      }
  }
}

TEST(ForestMaps, ReadAViewOfABiggerPosterior) {
  cv::Mat big(4, 5, CV_32FC3, cv::Scalar::all(0.9));
  knownPosterior().copyTo(big(cv::Rect(1, 1, 2, 2)));
  const cv::Mat view = big(cv::Rect(1, 1, 2, 2));  // rows not continuous
  ASSERT_FALSE(view.isContinuous());
  EXPECT_EQ(cv::norm(imaging::marginMap(view, knownLabel), imaging::marginMap(knownPosterior(), knownLabel), cv::NORM_INF), 0);
  EXPECT_FLOAT_EQ(imaging::classProbabilityMap(view, knownLabel, 0).at<float>(0, 0), 0.7f);
}

TEST(ForestMaps, EmptyWithoutAPosteriorAndRefuseWhatDoesNotFit) {
  EXPECT_TRUE(imaging::classProbabilityMap(cv::Mat(), cv::Mat(), 0).empty());
  EXPECT_TRUE(imaging::marginMap(cv::Mat(), cv::Mat()).empty());
  const cv::Mat posterior = knownPosterior();
  EXPECT_THROW(imaging::marginMap(posterior, cv::Mat(3, 2, CV_16UC1, cv::Scalar(1))), InvalidArgumentError);
  EXPECT_THROW(imaging::marginMap(posterior, cv::Mat()), InvalidArgumentError);
  EXPECT_THROW(imaging::marginMap(posterior, cv::Mat(2, 2, CV_8UC1, cv::Scalar(1))), InvalidArgumentError);
  EXPECT_THROW(imaging::marginMap(cv::Mat(2, 2, CV_64FC3, cv::Scalar::all(0)), knownLabel), InvalidArgumentError);
  EXPECT_THROW(imaging::classProbabilityMap(posterior, knownLabel, 3), InvalidArgumentError);
  EXPECT_THROW(imaging::classProbabilityMap(posterior, knownLabel, -1), InvalidArgumentError);
}

TEST(ForestMaps, RenderedOnTheDepthScaleWithTheirOwnRange) {
  const cv::Mat m = imaging::marginMap(knownPosterior(), knownLabel);
  const cv::Vec3b grey(40, 40, 40);
  const cv::Mat picture = imaging::renderForestMap(m, grey);
  EXPECT_EQ(cv::norm(picture, imaging::renderDepth(m, {0.0, 1.0}, grey), cv::NORM_INF), 0);
  EXPECT_EQ(picture.at<cv::Vec3b>(1, 0), grey);
  cv::Mat entropy = (cv::Mat_<float>(1, 3) << 0.0f, NAN, 1.5f);
  EXPECT_EQ(cv::norm(imaging::renderUncertainty(entropy, 5, grey), imaging::renderDepth(entropy, {0.0, std::log2(5.0)}, grey), cv::NORM_INF), 0);
  // Fewer than two classes: the scale still spans one bit.
  EXPECT_EQ(cv::norm(imaging::renderUncertainty(entropy, 1, grey), imaging::renderDepth(entropy, {0.0, 1.0}, grey), cv::NORM_INF), 0);
  EXPECT_EQ(imaging::renderUncertainty(entropy, 5, grey).at<cv::Vec3b>(0, 1), grey);
}

TEST(RemovedPixels, EachReasonInItsColour) {
  // The codes are core/preprocess's (imaging does not include it).
  EXPECT_EQ(imaging::removedColour(static_cast<unsigned char>(preprocess::Removed::NoDepth)), cv::Vec3b(255, 0, 255));
  EXPECT_EQ(imaging::removedColour(static_cast<unsigned char>(preprocess::Removed::LowAmplitude)), cv::Vec3b(160, 60, 0));
  EXPECT_EQ(imaging::removedColour(static_cast<unsigned char>(preprocess::Removed::JumpEdge)), cv::Vec3b(0, 215, 255));
  EXPECT_EQ(imaging::removedColour(static_cast<unsigned char>(preprocess::Removed::Kept)), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(imaging::removedColour(200), cv::Vec3b(0, 0, 0));
}

TEST(RemovedPixels, PaintedOverTheDepthPictureKeptOnesStay) {
  cv::Mat picture(1, 5, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat removed = (cv::Mat_<unsigned char>(1, 5) << 0, static_cast<unsigned char>(preprocess::Removed::NoDepth),
                           static_cast<unsigned char>(preprocess::Removed::LowAmplitude), static_cast<unsigned char>(preprocess::Removed::JumpEdge), 9);
  imaging::paintRemoved(picture, removed);
  EXPECT_EQ(picture.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(picture.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 255));
  EXPECT_EQ(picture.at<cv::Vec3b>(0, 2), cv::Vec3b(160, 60, 0));
  EXPECT_EQ(picture.at<cv::Vec3b>(0, 3), cv::Vec3b(0, 215, 255));
  EXPECT_EQ(picture.at<cv::Vec3b>(0, 4), cv::Vec3b(0, 0, 0));
}

TEST(RemovedPixels, NothingRemovedPaintsNothingAndWrongSizesAreRefused) {
  cv::Mat picture(2, 3, CV_8UC3, cv::Scalar(1, 2, 3));
  imaging::paintRemoved(picture, cv::Mat());
  EXPECT_EQ(cv::countNonZero(picture.reshape(1) != cv::Mat(2, 3, CV_8UC3, cv::Scalar(1, 2, 3)).reshape(1)), 0);
  EXPECT_THROW(imaging::paintRemoved(picture, cv::Mat(3, 2, CV_8UC1, cv::Scalar(1))), InvalidArgumentError);
  EXPECT_THROW(imaging::paintRemoved(picture, cv::Mat(2, 3, CV_16UC1, cv::Scalar(1))), InvalidArgumentError);
  cv::Mat grey(2, 3, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(imaging::paintRemoved(grey, cv::Mat(2, 3, CV_8UC1, cv::Scalar(1))), InvalidArgumentError);
}

}  // namespace
}  // namespace tof

// The runtime library as a consumer uses it (it links tof_runtime only): the numbers of tofcli
// predict on the demo recording's frame, bit for bit, through the C++ and the C interface; and
// the refusals (a newer model file, sizes that do not fit, colour missing). The data come from
// make_runtime_data.sh (the CTest fixture), in $TOF_RUNTIME_DATA.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <tof/runtime.h>
#include <tof/runtime.hpp>

#include "npy_read.hpp"

namespace rt = tof::runtime;

namespace {

std::string data(const std::string& name) {
  const char* d = std::getenv("TOF_RUNTIME_DATA");
  return std::string(d ? d : "runtime-data") + "/" + name;
}

struct FrameArrays {
  explicit FrameArrays(const std::string& dir = "frame")
      : depth(npy::read(data(dir + "/depth.npy"))), amplitude(npy::read(data(dir + "/amplitude.npy"))),
        colour(npy::read(data(dir + "/colour0.npy"))) {}
  npy::Array depth, amplitude, colour;

  rt::FrameInput input(bool withColour = true) const {
    rt::FrameInput in;
    in.depth = {depth.as<float>(), static_cast<int>(depth.shape[1]), static_cast<int>(depth.shape[0])};
    in.amplitude = {amplitude.as<std::uint16_t>(), static_cast<int>(amplitude.shape[1]), static_cast<int>(amplitude.shape[0])};
    if (withColour) in.colour = {colour.as<std::uint8_t>(), static_cast<int>(colour.shape[1]), static_cast<int>(colour.shape[0])};
    return in;
  }
};

template <class T>
bool sameBits(const T* got, size_t n, const npy::Array& want) {
  return want.bytes.size() == n * sizeof(T) && std::memcmp(want.bytes.data(), got, want.bytes.size()) == 0;
}

void expectTofcliNumbers(const rt::Prediction& p, const std::string& model) {
  const std::string dir = "pred-" + model + "/";
  const npy::Array labels = npy::read(data(dir + "labels.npy")), post = npy::read(data(dir + "posteriors.npy")),
                   entropy = npy::read(data(dir + "entropy.npy"));
  ASSERT_EQ(post.shape.size(), 3u);
  EXPECT_EQ(p.height, static_cast<int>(post.shape[0]));
  EXPECT_EQ(p.width, static_cast<int>(post.shape[1]));
  EXPECT_EQ(p.classCount, static_cast<int>(post.shape[2]));
  EXPECT_TRUE(sameBits(p.labels.data(), p.labels.size(), labels)) << "labels differ from tofcli predict";
  EXPECT_TRUE(sameBits(p.posteriors.data(), p.posteriors.size(), post)) << "posteriors differ from tofcli predict";
  EXPECT_TRUE(sameBits(p.entropy.data(), p.entropy.size(), entropy)) << "entropy differs from tofcli predict";
}

template <class F>
rt::Error errorOf(F&& f) {
  try {
    f();
  } catch (const rt::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no tof::runtime::Error thrown";
  return rt::Error(rt::ErrorKind::Internal, "");
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(Runtime, ColourModelGivesTofcliPredictNumbersBitForBit) {
  const rt::Model model(data("colour.tofforest"));
  EXPECT_TRUE(model.needsColour());
  EXPECT_EQ(model.colourCamera(), 0);
  const rt::Calibration rig = rt::Calibration::load(data("rec/calibration.json"));
  const FrameArrays f;
  const rt::Prediction p = model.predict(f.input(), rig);
  expectTofcliNumbers(p, "colour");
  EXPECT_GT(p.classifiedPixels, 1000);
}

TEST(Runtime, RgbColourAndRowStridesGiveTheSameNumbers) {
  const rt::Model model(data("colour.tofforest"));
  const rt::Calibration rig = rt::Calibration::load(data("rec/calibration.json"));
  const FrameArrays f;
  rt::FrameInput in = f.input();
  // The colour image as RGB, in rows padded to 4 extra bytes.
  const int w = in.colour.width, h = in.colour.height, stride = 3 * w + 4;
  std::vector<std::uint8_t> rgb(static_cast<size_t>(stride) * static_cast<size_t>(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) rgb[static_cast<size_t>(y * stride + 3 * x + c)] = in.colour.data[(y * w + x) * 3 + (2 - c)];
  in.colour = {rgb.data(), w, h, stride};
  in.colourOrder = rt::ColourOrder::Rgb;
  const std::vector<std::uint8_t> before = rgb;
  expectTofcliNumbers(model.predict(in, rig), "colour");
  EXPECT_EQ(rgb, before) << "predict wrote into the caller's colour image";
}

TEST(Runtime, LargeFrameGivesTofcliPredictNumbersBitForBit) {
  const rt::Model model(data("large.tofforest"));
  const rt::Calibration rig = rt::Calibration::load(data("rec-large/calibration.json"));
  EXPECT_EQ(rig.tofCamera().width, 640);
  const FrameArrays f("frame-large");
  expectTofcliNumbers(model.predict(f.input(), rig), "large");
}

TEST(Runtime, DepthOnlyModelNeedsNoColour) {
  const rt::Model model(data("depth.tofforest"));
  EXPECT_FALSE(model.needsColour());
  const std::vector<std::string> kinds = model.featureKinds();
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), "texture"), 0);
  const FrameArrays f;
  expectTofcliNumbers(model.predict(f.input(false), rt::Calibration::load(data("rec/calibration.json"))), "depth");
}

TEST(Runtime, PredictFromTwoThreadsAtOnce) {
  const rt::Model model(data("colour.tofforest"));
  const rt::Calibration rig = rt::Calibration::load(data("rec/calibration.json"));
  const FrameArrays f;
  rt::Prediction a, b;
  std::thread t([&] { a = model.predict(f.input(), rig); });
  b = model.predict(f.input(), rig);
  t.join();
  expectTofcliNumbers(a, "colour");
  expectTofcliNumbers(b, "colour");
}

TEST(Runtime, OneThreadGivesTheSameNumbers) {
  rt::Model model(data("colour.tofforest"));
  model.setThreadLimit(1);
  EXPECT_EQ(model.threadLimit(), 1);
  const FrameArrays f;
  expectTofcliNumbers(model.predict(f.input(), rt::Calibration::load(data("rec/calibration.json"))), "colour");
  EXPECT_EQ(errorOf([&] { model.setThreadLimit(-2); }).kind(), rt::ErrorKind::BadInput);
}

TEST(Runtime, CalibrationFromNumbersEqualsTheFile) {
  const rt::Calibration file = rt::Calibration::load(data("rec/calibration.json"));
  rt::Calibration tofOnly(file.tofCamera());
  EXPECT_EQ(tofOnly.colourCameraCount(), 0);
  EXPECT_EQ(tofOnly.tofCamera().width, 176);
  // A depth-only model on the ToF camera alone: the same numbers as with the whole rig.
  const rt::Model model(data("depth.tofforest"));
  const FrameArrays f;
  expectTofcliNumbers(model.predict(f.input(false), tofOnly), "depth");
}

TEST(RuntimeBadInput, NewerModelVersionIsRefusedNamingBothVersions) {
  const rt::Error e = errorOf([] { rt::Model m(data("newer.tofforest")); });
  EXPECT_EQ(e.kind(), rt::ErrorKind::UnsupportedVersion);
  EXPECT_TRUE(contains(e.what(), "newer.tofforest")) << e.what();
  EXPECT_TRUE(contains(e.what(), "version 2; this build reads up to 1")) << e.what();
  EXPECT_EQ(rt::modelFormatVersion(), 1);
}

TEST(RuntimeBadInput, ColourModelWithoutColourSaysWhatToPass) {
  const rt::Model model(data("colour.tofforest"));
  const FrameArrays f;
  const rt::Error e = errorOf([&] { model.predict(f.input(false), rt::Calibration::load(data("rec/calibration.json"))); });
  EXPECT_EQ(e.kind(), rt::ErrorKind::MissingInput);
  EXPECT_TRUE(contains(e.what(), "features read colour")) << e.what();
  EXPECT_TRUE(contains(e.what(), "colour camera 0 (640x480")) << e.what();
}

TEST(RuntimeBadInput, SizesThatDoNotFitTheCalibration) {
  const rt::Model model(data("colour.tofforest"));
  const rt::Calibration rig = rt::Calibration::load(data("rec/calibration.json"));
  const FrameArrays f;
  rt::FrameInput in = f.input();
  in.depth.width = 170;
  rt::Error e = errorOf([&] { model.predict(in, rig); });
  EXPECT_EQ(e.kind(), rt::ErrorKind::BadInput);
  EXPECT_TRUE(contains(e.what(), "depth image is 170x144 but the calibration's ToF camera is 176x144")) << e.what();
  in = f.input();
  in.colour.height = 240;
  e = errorOf([&] { model.predict(in, rig); });
  EXPECT_TRUE(contains(e.what(), "colour image is 640x240 but colour camera 0 of the calibration is 640x480")) << e.what();
  in = f.input();
  in.depth.data = nullptr;
  EXPECT_EQ(errorOf([&] { model.predict(in, rig); }).kind(), rt::ErrorKind::MissingInput);
}

TEST(RuntimeBadInput, MissingAndBrokenFiles) {
  const rt::Error missing = errorOf([] { rt::Model m(data("no-such.tofforest")); });
  EXPECT_EQ(missing.kind(), rt::ErrorKind::FileNotFound);
  EXPECT_TRUE(contains(missing.what(), "no-such.tofforest")) << missing.what();
  const rt::Error notModel = errorOf([] { rt::Model m(data("rec/calibration.json")); });
  EXPECT_EQ(notModel.kind(), rt::ErrorKind::UnsupportedVersion);  // another format
  EXPECT_TRUE(contains(notModel.what(), "tofworkbench.pixel-forest")) << notModel.what();
  EXPECT_EQ(errorOf([] { rt::Calibration::load(data("colour.tofforest")); }).kind(), rt::ErrorKind::UnsupportedVersion);
}

TEST(RuntimeCApi, SameNumbersAndErrorsAsStrings) {
  tof_model* model = tof_model_open(data("colour.tofforest").c_str());
  ASSERT_NE(model, nullptr) << tof_last_error();
  tof_calibration* rig = tof_calibration_load(data("rec/calibration.json").c_str());
  ASSERT_NE(rig, nullptr) << tof_last_error();
  EXPECT_EQ(tof_model_class_count(model), 4);
  EXPECT_STREQ(tof_model_class_name(model, 0), "background");
  EXPECT_EQ(tof_model_needs_colour(model), 1);
  int w = 0, h = 0;
  EXPECT_EQ(tof_calibration_tof_size(rig, &w, &h), 0);
  EXPECT_EQ(w, 176);
  const FrameArrays f;
  tof_frame frame{f.depth.as<float>(), f.amplitude.as<std::uint16_t>(), 176, 144, nullptr, 0, 0, 0};
  EXPECT_EQ(tof_predict(model, rig, &frame), nullptr);
  EXPECT_EQ(tof_last_error_kind(), TOF_ERROR_MISSING_INPUT);
  EXPECT_TRUE(contains(tof_last_error(), "features read colour")) << tof_last_error();
  frame.colour = f.colour.as<std::uint8_t>(), frame.colour_width = 640, frame.colour_height = 480;
  tof_prediction* p = tof_predict(model, rig, &frame);
  ASSERT_NE(p, nullptr) << tof_last_error();
  const npy::Array labels = npy::read(data("pred-colour/labels.npy")), post = npy::read(data("pred-colour/posteriors.npy"));
  EXPECT_TRUE(sameBits(tof_prediction_labels(p), 176 * 144, labels));
  EXPECT_TRUE(sameBits(tof_prediction_posteriors(p), 176 * 144 * 4, post));
  tof_prediction_free(p);
  EXPECT_EQ(tof_model_class_name(model, 9), nullptr);
  EXPECT_TRUE(contains(tof_last_error(), "no class 9 (the model has 4)")) << tof_last_error();
  EXPECT_EQ(tof_model_open(data("newer.tofforest").c_str()), nullptr);
  EXPECT_EQ(tof_last_error_kind(), TOF_ERROR_UNSUPPORTED_VERSION);
  EXPECT_TRUE(contains(tof_last_error(), "reads up to 1")) << tof_last_error();
  EXPECT_EQ(tof_model_open(nullptr), nullptr);
  EXPECT_EQ(tof_last_error_kind(), TOF_ERROR_BAD_INPUT);
  tof_calibration_free(rig);
  tof_model_close(model);
  EXPECT_STREQ(tof_runtime_version(), rt::version());
}

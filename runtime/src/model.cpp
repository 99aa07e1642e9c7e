#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/task_arena.h>

#include <cmath>

#include "core/features/frame_features.h"
#include "core/forest/model_file.h"
#include "core/forest/pixel_forest.h"
#include "runtime/src/engine.h"

namespace tof::runtime {

// The model format this build reads (core/forest/model_file.cpp writes version 1).

int modelFormatVersion() { return forest::kPixelModelFormatVersion; }
const char* version() { return TOF_RUNTIME_VERSION; }

struct Model::Impl {
  std::string path;
  forest::PixelModel model;
  features::FeatureSpec spec;  // what the trees read (forest::predictionSpec), as tofcli predict prepares frames
  std::vector<ClassInfo> classes;
  bool texture = false;
  int threads = 0;
};

namespace {

std::string size(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

template <class T>
cv::Mat wrap(const ImageView<T>& v, int type) {
  const size_t step = v.rowStride > 0 ? static_cast<size_t>(v.rowStride) : static_cast<size_t>(cv::Mat::AUTO_STEP);
  return cv::Mat(v.height, v.width, type, const_cast<T*>(v.data), step);
}

template <class T>
void checkView(const ImageView<T>& v, const char* what, std::size_t pixelBytes) {
  if (v.width <= 0 || v.height <= 0) throw Error(ErrorKind::BadInput, std::string("the ") + what + " image has no pixels (" + size(v.width, v.height) + ")");
  if (v.rowStride != 0 && v.rowStride < static_cast<std::ptrdiff_t>(pixelBytes * static_cast<size_t>(v.width)))
    throw Error(ErrorKind::BadInput, std::string("the ") + what + " image's row stride of " + std::to_string(v.rowStride) +
                                         " bytes is less than a row (" + std::to_string(pixelBytes * static_cast<size_t>(v.width)) + ")");
}

}  // namespace

Model::Model(const std::string& path) : impl_(std::make_unique<Impl>()) {
  translateErrors([&] {
    impl_->path = path;
    impl_->model = forest::readPixelModel(path);
    impl_->spec = forest::predictionSpec(impl_->model);
    impl_->texture = impl_->spec.uses(features::FeatureKind::Texture) || impl_->spec.uses(features::FeatureKind::StandardTexture);
    for (const tof::labels::ClassInfo& c : impl_->model.classes.classes())
      impl_->classes.push_back({c.id, c.name, c.colour.r, c.colour.g, c.colour.b});
  });
}

Model::~Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

const std::vector<ClassInfo>& Model::classes() const { return impl_->classes; }
bool Model::needsColour() const { return impl_->texture; }
int Model::colourCamera() const { return impl_->spec.textureCamera; }
bool Model::usesAmplitude() const { return impl_->model.preprocess.amplitudeFilter; }
std::vector<std::string> Model::featureKinds() const {
  std::vector<std::string> kinds;
  for (const features::FeatureGroup& g : impl_->spec.groups) kinds.emplace_back(features::kindName(g.kind));
  return kinds;
}

void Model::setThreadLimit(int threads) {
  if (threads < 0) throw Error(ErrorKind::BadInput, "the thread limit must be 0 (all cores) or more, not " + std::to_string(threads));
  impl_->threads = threads;
}
int Model::threadLimit() const { return impl_->threads; }

Prediction Model::predict(const FrameInput& in, const Calibration& calibration) const {
  const Rig& rig = calibration.impl().rig;
  const int W = rig.tof.width(), H = rig.tof.height();
  // Sizes and inputs first, with messages in the caller's terms, before any work.
  if (in.depth.empty()) throw Error(ErrorKind::MissingInput, "no depth image: the frame needs depth (float32 metres, " + size(W, H) + ")");
  checkView(in.depth, "depth", sizeof(float));
  if (in.depth.width != W || in.depth.height != H)
    throw Error(ErrorKind::BadInput, "the depth image is " + size(in.depth.width, in.depth.height) +
                                         " but the calibration's ToF camera is " + size(W, H));
  if (!in.amplitude.empty()) {
    checkView(in.amplitude, "amplitude", sizeof(std::uint16_t));
    if (in.amplitude.width != W || in.amplitude.height != H)
      throw Error(ErrorKind::BadInput, "the amplitude image is " + size(in.amplitude.width, in.amplitude.height) +
                                           " but the depth image is " + size(W, H));
  }
  const int cam = impl_->spec.textureCamera;
  const bool rigHasCamera = cam < static_cast<int>(rig.colour.size());
  const CameraModel& colourCam = rigHasCamera ? rig.colour[static_cast<size_t>(cam)].camera : rig.tof;
  if (impl_->texture && in.colour.empty())
    throw Error(ErrorKind::MissingInput,
                impl_->path + ": this model's features read colour (texture features, colour camera " + std::to_string(cam) +
                    ") but the frame has no colour image; pass the " +
                    (rigHasCamera ? "image of colour camera " + std::to_string(cam) + " (" + size(colourCam.width(), colourCam.height()) + ", 8-bit, 3 channels)"
                                  : "colour image registered onto the depth grid (" + size(W, H) + ", 8-bit, 3 channels), or a calibration with colour camera " + std::to_string(cam)));
  if (impl_->texture) {
    checkView(in.colour, "colour", 3);
    if (in.colour.width != colourCam.width() || in.colour.height != colourCam.height())
      throw Error(ErrorKind::BadInput, "the colour image is " + size(in.colour.width, in.colour.height) + " but " +
                                           (rigHasCamera ? "colour camera " + std::to_string(cam) + " of the calibration is "
                                                         : std::string("a colour image registered onto the depth grid is ")) +
                                           size(colourCam.width(), colourCam.height()));
  }
  return translateErrors([&] {
    // The frame as a recording reader hands it to tofcli predict: invalid depth NaN, then the
    // calibration's depth correction.
    io::Frame frame;
    frame.depth = wrap(in.depth, CV_32FC1).clone();
    for (int y = 0; y < frame.depth.rows; ++y) {
      float* z = frame.depth.ptr<float>(y);
      for (int x = 0; x < frame.depth.cols; ++x)
        if (!(z[x] > 0)) z[x] = NAN;
    }
    applyDepthCorrection(frame.depth, rig.tofDepthCorrection);
    if (!in.amplitude.empty()) frame.amplitude = wrap(in.amplitude, CV_16UC1);
    if (impl_->texture) {
      cv::Mat image = wrap(in.colour, CV_8UC3);
      if (in.colourOrder == ColourOrder::Rgb) {  // into a new image: the caller's stays as it is
        cv::Mat bgr;
        cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
        image = bgr;
      }
      frame.colour.resize(rigHasCamera ? static_cast<size_t>(cam) + 1 : 1);
      frame.colour.back() = image;
    }
    forest::PixelPrediction p;
    auto run = [&] {
      const features::FrameFeatures ff = features::prepareFrame(frame, rig, impl_->spec, impl_->model.preprocess);
      p = forest::predictFrame(impl_->model, ff);
    };
    if (impl_->threads > 0) {
      tbb::task_arena arena(impl_->threads);
      arena.execute(run);
    } else {
      run();
    }
    Prediction out;
    out.width = W, out.height = H, out.classCount = impl_->model.classCount();
    out.classifiedPixels = p.classified;
    const cv::Mat labels = p.label.isContinuous() ? p.label : p.label.clone();
    const cv::Mat post = p.posterior.isContinuous() ? p.posterior : p.posterior.clone();
    const cv::Mat entropy = p.entropy.isContinuous() ? p.entropy : p.entropy.clone();
    out.labels.assign(labels.ptr<std::uint16_t>(), labels.ptr<std::uint16_t>() + labels.total());
    out.posteriors.assign(post.ptr<float>(), post.ptr<float>() + post.total() * static_cast<size_t>(post.channels()));
    out.entropy.assign(entropy.ptr<float>(), entropy.ptr<float>() + entropy.total());
    return out;
  });
}

}  // namespace tof::runtime

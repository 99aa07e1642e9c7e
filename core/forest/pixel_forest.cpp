#include "core/forest/pixel_forest.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "core/error/errors.h"
#include "core/serial/json_file.h"
#include "core/serial/digest.h"

namespace tof::forest {


PixelModel trainPixelModel(const std::vector<features::FrameFeatures>& frames, const std::vector<cv::Mat>& labels,
                           const ClassTable& classes, const features::FeatureSpec& spec, const PreprocessSettings& preprocess,
                           const ForestSettings& settings, const JobControl& job, features::FeatureCache* cache) {
  const auto start = std::chrono::steady_clock::now();
  settings.validate();
  spec.validate();
  preprocess.validate();
  if (frames.empty()) throw InvalidArgumentError("training needs at least one frame");
  if (cache && !cache->serves(spec)) throw InvalidArgumentError("the feature cache was made for other feature settings");
  const features::PixelSet pixels = features::gridPixels(frames, spec.subsampling, &labels);

  // Classes that occur, in the order of the class table.
  std::map<std::uint16_t, long> count;
  for (size_t i = 0; i < pixels.size(); ++i)
    ++count[labels[static_cast<size_t>(pixels.frame[i])].at<std::uint16_t>(pixels.y[i], pixels.x[i])];
  for (const auto& [id, n] : count)
    if (!classes.find(id))
      throw InvalidArgumentError("label " + std::to_string(id) + " (" + std::to_string(n) + " pixels) is not in the class table");
  PixelModel model;
  std::map<std::uint16_t, int> index;
  for (const ClassInfo& c : classes.classes())
    if (count.count(c.id)) {
      index[c.id] = static_cast<int>(model.classes.size());
      model.classes.add(c);
    }
  if (model.classes.size() < 2) {
    std::string have;
    for (const ClassInfo& c : model.classes.classes()) have += " '" + c.name + "'";
    throw InvalidArgumentError("training needs labelled pixels (with valid depth) of at least two classes; found " +
                               std::to_string(model.classes.size()) + (have.empty() ? "" : ":" + have));
  }

  const std::vector<features::NodeFunction> pool = cache ? cache->pool() : features::drawPool(spec);
  TabularData data;
  data.classes = static_cast<int>(model.classes.size());
  data.labels.reserve(pixels.size());
  for (size_t i = 0; i < pixels.size(); ++i)
    data.labels.push_back(index[labels[static_cast<size_t>(pixels.frame[i])].at<std::uint16_t>(pixels.y[i], pixels.x[i])]);
  JobControl featureJob{job.progress ? ProgressSink([&](long d, long t, const std::string&) { job.report(d, t, "computing features"); })
                                     : ProgressSink(),
                        job.cancel};
  data.features = cache ? cache->rows(frames, pixels, featureJob) : features::featureMatrix(pool, frames, pixels, featureJob);

  model.spec = spec;
  model.preprocess = preprocess;
  model.forestSettings = settings;
  model.forest = RandomForest::train(data, settings, job);
  const std::vector<int> used = model.forest.compactFeatures();
  for (int k : used) model.functions.push_back(pool[static_cast<size_t>(k)]);

  Provenance& p = model.provenance;
  p.createdUtc = detail::utcNow();
  p.trainingPixels = static_cast<long>(pixels.size());
  p.trainingFrames = static_cast<int>(frames.size());
  const std::uint64_t h = xxh3(data.labels.data(), data.labels.size() * sizeof(int));
  p.dataDigest = kDataDigestPrefix + hex64(xxh3(data.features.data, data.features.total() * sizeof(float), h));
  p.trainingSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  p.oobAccuracy = model.forest.oobAccuracy();
  p.oobClassAverage = model.forest.oobClassAverage();
  return model;
}

evaluation::ConfusionMatrix confusionOn(const PixelModel& model, const std::vector<features::FrameFeatures>& frames,
                                        const std::vector<cv::Mat>& truth) {
  if (frames.size() != truth.size()) throw InvalidArgumentError("one ground-truth image per frame is needed");
  evaluation::ConfusionMatrix cm(model.classes);
  for (size_t i = 0; i < frames.size(); ++i) cm.add(truth[i], predictFrame(model, frames[i]).label);
  return cm;
}

features::FeatureSpec predictionSpec(const PixelModel& model) {
  features::FeatureSpec spec = model.spec;
  std::vector<features::FeatureGroup> read;
  for (const features::FeatureGroup& g : spec.groups) {
    bool used = false;
    for (const features::NodeFunction& f : model.functions) used = used || f.kind == g.kind;
    if (used) read.push_back(g);
  }
  if (!read.empty()) spec.groups = read;
  return spec;
}

PixelPrediction predictFrame(const PixelModel& m, const features::FrameFeatures& ff) {
  const int C = m.classCount(), W = ff.width(), H = ff.height(), step = m.spec.subsampling;
  if (static_cast<int>(m.functions.size()) != m.forest.featureCount())
    throw InvalidArgumentError("the model's node functions do not match its forest");
  PixelPrediction out;
  // Filled row by row below, in parallel (at 640x480 the posteriors alone are 10 MB).
  out.posterior.create(H, W, CV_32FC(C));
  out.label.create(H, W, CV_16UC1);
  out.entropy.create(H, W, CV_32FC1);
  std::vector<std::uint16_t> ids;
  for (const ClassInfo& c : m.classes.classes()) ids.push_back(c.id);
  std::atomic<int> classified{0};
  const int gh = (H + step - 1) / step;
  tbb::parallel_for(tbb::blocked_range<int>(0, gh, 2), [&](const tbb::blocked_range<int>& rows) {
    int n = 0;
    std::vector<float> post(static_cast<size_t>(C));
    std::vector<int> evaluatedAt(m.functions.size(), -1);  // pixel index each function's value is for
    std::vector<float> value(m.functions.size());
    for (int gy = rows.begin(); gy != rows.end(); ++gy) {
      const int y = gy * step;
      for (int yy = y; yy < std::min(H, y + step); ++yy) {
        out.posterior.row(yy).setTo(0);
        out.label.row(yy).setTo(0);
        out.entropy.row(yy).setTo(NAN);
      }
      for (int x = 0; x < W; x += step) {
        if (!std::isfinite(ff.points.at<cv::Vec3f>(y, x)[2])) continue;
        std::fill(post.begin(), post.end(), 0.0f);
        // A pixel's paths through different trees often test the same node function (training
        // picks the strongest ones again): each is evaluated once per pixel.
        const int id = y * W + x;
        m.forest.accumulatePosterior(
            [&](int k) {
              const auto i = static_cast<size_t>(k);
              if (evaluatedAt[i] != id) evaluatedAt[i] = id, value[i] = features::evaluate(m.functions[i], ff, x, y);
              return value[i];
            },
            post.data());
        int best = 0;
        float entropy = 0;
        for (int c = 0; c < C; ++c) {
          if (post[static_cast<size_t>(c)] > post[static_cast<size_t>(best)]) best = c;
          const float p = post[static_cast<size_t>(c)];
          if (p > 0) entropy -= p * std::log2(p);
        }
        ++n;
        // The grid pixel speaks for its cell; cell pixels without depth stay unclassified.
        for (int yy = y; yy < std::min(H, y + step); ++yy)
          for (int xx = x; xx < std::min(W, x + step); ++xx) {
            if (!std::isfinite(ff.points.at<cv::Vec3f>(yy, xx)[2])) continue;
            std::copy(post.begin(), post.end(), out.posterior.ptr<float>(yy) + static_cast<size_t>(C) * xx);
            out.label.at<std::uint16_t>(yy, xx) = ids[static_cast<size_t>(best)];
            out.entropy.at<float>(yy, xx) = entropy;
          }
      }
    }
    classified += n;
  });
  out.classified = classified;
  return out;
}

}  // namespace tof::forest

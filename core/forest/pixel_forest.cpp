#include "core/forest/pixel_forest.h"
#include "core/forest/pixel_predict.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <ctime>

#include "core/distributed/communicator.h"
#include "core/error/errors.h"
#include "core/forest/sharded_training.h"
#include "core/serial/json_file.h"
#include "core/serial/digest.h"

namespace tof::forest {


namespace {

/// trainPixelModel on this process's frames of `comm`'s (one process: all of them), features
/// from `cache` when there is one (single process only).
PixelModel trainOn(const std::vector<features::FrameFeatures>& frames, const std::vector<cv::Mat>& labels,
                   const labels::ClassTable& classes, const features::FeatureSpec& spec, const preprocess::PreprocessSettings& preprocess,
                   const ForestSettings& settings, const JobControl& job, features::FeatureCache* cache,
                   distributed::Communicator& comm, const TreeGroups& groups) {
  const auto start = std::chrono::steady_clock::now();
  settings.validate();
  spec.validate();
  preprocess.validate();
  if (frames.empty()) throw InvalidArgumentError("training needs at least one frame");
  if (cache && !cache->serves(spec)) throw InvalidArgumentError("the feature cache was made for other feature settings");
  // Steps that can fail on one process only end in agree(): all fail together, or none.
  features::PixelSet pixels;
  std::vector<std::int64_t> count(classes.size(), 0);  // labelled pixels per class table entry, all processes
  std::exception_ptr failed;
  try {
    pixels = features::gridPixels(frames, spec.subsampling, &labels);
    std::map<std::uint16_t, long> byId;
    for (size_t i = 0; i < pixels.size(); ++i)
      ++byId[labels[static_cast<size_t>(pixels.frame[i])].at<std::uint16_t>(pixels.y[i], pixels.x[i])];
    for (const auto& [id, n] : byId)
      if (!classes.find(id))
        throw InvalidArgumentError("label " + std::to_string(id) + " (" + std::to_string(n) + " pixels) is not in the class table");
    for (size_t c = 0; c < classes.size(); ++c) {
      const auto it = byId.find(classes.classes()[c].id);
      if (it != byId.end()) count[c] = it->second;
    }
  } catch (...) {
    failed = std::current_exception();
  }
  distributed::agree(comm, failed);
  if (comm.size() > 1) comm.allreduceSum(count.data(), count.size());

  // Classes that occur, in the order of the class table.
  PixelModel model;
  std::map<std::uint16_t, int> index;
  for (size_t c = 0; c < classes.size(); ++c)
    if (count[c] > 0) {
      index[classes.classes()[c].id] = static_cast<int>(model.classes.size());
      model.classes.add(classes.classes()[c]);
    }
  if (model.classes.size() < 2) {
    std::string have;
    for (const labels::ClassInfo& c : model.classes.classes()) have += " '" + c.name + "'";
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
  try {
    if (pixels.size() > 0)
      data.features = cache ? cache->rows(frames, pixels, featureJob) : features::featureMatrix(pool, frames, pixels, featureJob);
  } catch (...) {
    failed = std::current_exception();
  }
  distributed::agree(comm, failed);

  model.spec = spec;
  model.preprocess = preprocess;
  model.forestSettings = settings;
  const int columns = static_cast<int>(pool.size());
  ShardedForest trained = trainSharded(data, columns, settings, comm, job, groups);
  model.forest = std::move(trained.forest);
  const std::vector<int> used = model.forest.compactFeatures();
  for (int k : used) model.functions.push_back(pool[static_cast<size_t>(k)]);

  // The digest: per frame, its rows' features seeded with its labels; then over the frames in
  // global order (each process fills its block of the list, the rest summed as zeros).
  const std::vector<std::int64_t> frameCounts = comm.allgather(static_cast<std::int64_t>(frames.size()));
  long firstFrame = 0, framesAll = 0;
  for (int r = 0; r < comm.size(); ++r) {
    if (r < comm.rank()) firstFrame += frameCounts[static_cast<size_t>(r)];
    framesAll += frameCounts[static_cast<size_t>(r)];
  }
  std::vector<std::int64_t> frameDigest(static_cast<size_t>(framesAll), 0);
  for (size_t i = 0, f = 0; f < frames.size(); ++f) {
    size_t end = i;
    while (end < pixels.size() && pixels.frame[end] == static_cast<int>(f)) ++end;
    const std::uint64_t h = serial::xxh3(data.labels.data() + i, (end - i) * sizeof(int));
    const std::uint64_t d = end > i ? serial::xxh3(data.features.ptr<float>(static_cast<int>(i)), (end - i) * static_cast<size_t>(columns) * sizeof(float), h) : h;
    std::memcpy(&frameDigest[static_cast<size_t>(firstFrame) + f], &d, sizeof d);
    i = end;
  }
  if (comm.size() > 1) comm.allreduceSum(frameDigest.data(), frameDigest.size());

  Provenance& p = model.provenance;
  p.createdUtc = serial::utcNow();
  p.trainingPixels = static_cast<long>(comm.sum(static_cast<std::int64_t>(pixels.size())));
  p.trainingFrames = static_cast<int>(framesAll);
  p.dataDigest = kFrameDataDigestPrefix + serial::hex64(serial::xxh3(frameDigest.data(), frameDigest.size() * sizeof(std::int64_t)));
  p.trainingSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  p.oobAccuracy = trained.oobAccuracy;
  p.oobClassAverage = trained.oobClassAverage;
  return model;
}

}  // namespace

PixelModel trainPixelModel(const std::vector<features::FrameFeatures>& frames, const std::vector<cv::Mat>& labels,
                           const labels::ClassTable& classes, const features::FeatureSpec& spec, const preprocess::PreprocessSettings& preprocess,
                           const ForestSettings& settings, const JobControl& job, features::FeatureCache* cache) {
  return trainOn(frames, labels, classes, spec, preprocess, settings, job, cache, distributed::singleProcess(), {});
}

PixelModel trainPixelModelSharded(const std::vector<features::FrameFeatures>& frames, const std::vector<cv::Mat>& labels,
                                  const labels::ClassTable& classes, const features::FeatureSpec& spec,
                                  const preprocess::PreprocessSettings& preprocess, const ForestSettings& settings,
                                  distributed::Communicator& comm, const JobControl& job, const TreeGroups& groups) {
  return trainOn(frames, labels, classes, spec, preprocess, settings, job, nullptr, comm, groups);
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

PredictSettings PredictSettings::of(const PixelModel& model, int width, int height) {
  PredictSettings s;
  const features::LargeFrameGeometry& lf = model.spec.largeFrames;
  s.coarseToFine = lf.coarseToFine && lf.appliesTo(width, height);
  return s;
}

PixelPrediction predictFrame(const PixelModel& m, const features::FrameFeatures& ff) {
  return predictFrame(m, ff, PredictSettings::of(m, ff.width(), ff.height()));
}

PixelPrediction predictFrame(const PixelModel& m, const features::FrameFeatures& ff, const PredictSettings& settings, int* walks) {
  const int C = m.classCount(), W = ff.width(), H = ff.height(), step = m.spec.subsampling;
  if (static_cast<int>(m.functions.size()) != m.forest.featureCount())
    throw InvalidArgumentError("the model's node functions do not match its forest");
  PixelPrediction out;
  // Filled row by row below, in parallel (at 640x480 the posteriors alone are 10 MB).
  out.posterior.create(H, W, CV_32FC(C));
  out.label.create(H, W, CV_16UC1);
  out.entropy.create(H, W, CV_32FC1);
  std::vector<std::uint16_t> ids;
  for (const labels::ClassInfo& c : m.classes.classes()) ids.push_back(c.id);
  std::atomic<int> classified{0}, walked{0};
  const int gh = (H + step - 1) / step, gw = (W + step - 1) / step;
  const bool coarse = settings.coarseToFine;
  // The grid pixel speaks for its cell; cell pixels without depth stay unclassified.
  const auto fillCell = [&](int x, int y, const float* post, std::uint16_t id, float entropy) {
    for (int yy = y; yy < std::min(H, y + step); ++yy)
      for (int xx = x; xx < std::min(W, x + step); ++xx) {
        if (!std::isfinite(ff.points.at<cv::Vec3f>(yy, xx)[2])) continue;
        std::copy_n(post, C, out.posterior.ptr<float>(yy) + static_cast<size_t>(C) * xx);
        out.label.at<std::uint16_t>(yy, xx) = id;
        out.entropy.at<float>(yy, xx) = entropy;
      }
  };
  // The walk of the grid pixels of grid rows `rows` that `walkHere(gx, gy)` names (pass 0: the
  // rows are cleared first) or, coarse-to-fine's second pass, that their coarse neighbours do not
  // decide.
  const auto pass = [&](int which, int rowStep) {
    tbb::parallel_for(tbb::blocked_range<int>(0, (gh + rowStep - 1) / rowStep, 2), [&](const tbb::blocked_range<int>& rows) {
      int n = 0, w = 0;
      std::vector<float> post(static_cast<size_t>(C));
      std::vector<int> evaluatedAt(m.functions.size(), -1);  // pixel index each function's value is for
      std::vector<float> value(m.functions.size());
      for (int r = rows.begin(); r != rows.end(); ++r) {
        const int gy = r * rowStep, y = gy * step;
        if (which == 0)
          for (int yy = y; yy < std::min(H, y + step); ++yy) {
            out.posterior.row(yy).setTo(0);
            out.label.row(yy).setTo(0);
            out.entropy.row(yy).setTo(NAN);
          }
        for (int gx = 0; gx < gw; ++gx) {
          const int x = gx * step;
          const bool isCoarse = gx % 2 == 0 && gy % 2 == 0;
          if (coarse && which == 0 && !isCoarse) continue;
          if (coarse && which == 1 && isCoarse) continue;
          if (!std::isfinite(ff.points.at<cv::Vec3f>(y, x)[2])) continue;
          ++n;
          if (coarse && which == 1) {
            // The coarse pixels around it: left and right, above and below, or the four diagonals.
            std::uint16_t agreed = 0;
            int fromX = -1, fromY = -1;
            bool same = true;
            for (int dy = -(gy % 2); dy <= gy % 2 && same; dy += 2)
              for (int dx = -(gx % 2); dx <= gx % 2 && same; dx += 2) {
                const int cx = gx + dx, cy = gy + dy;
                if (cx < 0 || cy < 0 || cx >= gw || cy >= gh) continue;
                const std::uint16_t l = out.label.at<std::uint16_t>(cy * step, cx * step);
                if (l == 0 || (agreed != 0 && l != agreed)) same = false;
                if (agreed == 0) fromX = cx * step, fromY = cy * step;
                agreed = l;
              }
            if (same && agreed != 0) {
              fillCell(x, y, out.posterior.ptr<float>(fromY) + static_cast<size_t>(C) * fromX, agreed, out.entropy.at<float>(fromY, fromX));
              continue;
            }
          }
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
          ++w;
          int best = 0;
          float entropy = 0;
          for (int c = 0; c < C; ++c) {
            if (post[static_cast<size_t>(c)] > post[static_cast<size_t>(best)]) best = c;
            const float p = post[static_cast<size_t>(c)];
            if (p > 0) entropy -= p * std::log2(p);
          }
          fillCell(x, y, post.data(), ids[static_cast<size_t>(best)], entropy);
        }
      }
      classified += n;
      walked += w;
    });
  };
  // Pass 0 clears every row (and walks all its grid pixels, or coarse-to-fine the coarse ones).
  pass(0, 1);
  if (coarse) pass(1, 1);
  out.classified = classified;
  if (walks) *walks = walked;
  return out;
}

}  // namespace tof::forest

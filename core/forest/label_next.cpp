#include "core/forest/label_next.h"

#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "core/error/errors.h"
#include "core/features/frame_features.h"
#include "core/forest/pixel_forest.h"
#include "core/io/recording.h"

namespace tof::forest {
namespace {

/// The uncertainty of one frame's prediction; nothing when no pixel was classified.
std::optional<FrameUncertainty> uncertaintyOf(int frame, const cv::Mat& e, double maxBits, int blockSize) {
  FrameUncertainty u;
  u.frame = frame;
  double sum = 0;
  long unsure = 0, count = 0;
  for (int y = 0; y < e.rows; ++y)
    for (int x = 0; x < e.cols; ++x) {
      const float v = e.at<float>(y, x);
      if (!std::isfinite(v)) continue;
      sum += v;
      unsure += v > 0.5 * maxBits;
      ++count;
    }
  if (count == 0) return std::nullopt;
  u.classified = static_cast<int>(count);
  u.meanEntropyBits = sum / static_cast<double>(count);
  u.unsureFraction = static_cast<double>(unsure) / static_cast<double>(count);
  // The worst block, counting only blocks that are mostly classified.
  for (int by = 0; by < e.rows; by += blockSize)
    for (int bx = 0; bx < e.cols; bx += blockSize) {
      const cv::Rect r(bx, by, std::min(blockSize, e.cols - bx), std::min(blockSize, e.rows - by));
      double s = 0;
      int c = 0;
      for (int y = r.y; y < r.y + r.height; ++y)
        for (int x = r.x; x < r.x + r.width; ++x)
          if (std::isfinite(e.at<float>(y, x))) s += e.at<float>(y, x), ++c;
      if (c * 2 < r.area()) continue;
      if (s / c > u.worstRegionBits) {
        u.worstRegionBits = s / c;
        u.worstRegion = r;
      }
    }
  return u;
}

}  // namespace

std::vector<FrameUncertainty> rankFramesForLabelling(const PixelModel& model, const io::RecordingReader& reader,
                                                     std::vector<int> frames, int maxFrames, int blockSize,
                                                     const JobControl& job) {
  if (blockSize < 2) throw InvalidArgumentError("the block size must be at least 2 pixels");
  const int n = reader.frameCount();
  if (frames.empty()) {
    const int m = std::min(n, std::max(1, maxFrames));
    for (int k = 0; k < m; ++k) frames.push_back(m == 1 ? 0 : static_cast<int>(std::lround(k * (n - 1.0) / (m - 1))));
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  }
  const double maxBits = std::log2(std::max(2, model.classCount()));
  const features::FeatureSpec spec = predictionSpec(model);
  std::vector<FrameUncertainty> out;
  // Two frames in flight: the next one is read and decoded (one core) while this one is
  // prepared and predicted (all cores), so the reading is hidden behind the computing.
  struct Item {
    int frame = 0;
    std::unique_ptr<io::Frame> data;  // null: unreadable
    std::optional<FrameUncertainty> u;
  };
  size_t next = 0;
  long done = 0;
  const long total = static_cast<long>(frames.size());
  job.report(0, total, "ranking frames by uncertainty");
  tbb::parallel_pipeline(
      2,
      tbb::make_filter<void, std::shared_ptr<Item>>(
          tbb::filter_mode::serial_in_order,
          [&](tbb::flow_control& fc) -> std::shared_ptr<Item> {
            if (next == frames.size()) {
              fc.stop();
              return nullptr;
            }
            job.checkCancelled();
            auto item = std::make_shared<Item>();
            item->frame = frames[next++];
            try {
              item->data = std::make_unique<io::Frame>(reader.readFrame(item->frame));
            } catch (const CancelledError&) {
              throw;
            } catch (const Error&) {
              // a broken frame is reported where it is shown; the ranking goes on without it
            }
            return item;
          }) &
          tbb::make_filter<std::shared_ptr<Item>, std::shared_ptr<Item>>(
              tbb::filter_mode::parallel,
              [&](std::shared_ptr<Item> item) {
                if (!item->data) return item;
                try {
                  const PixelPrediction p = predictFrame(model, features::prepareFrame(*item->data, reader.rig(), spec, model.preprocess, job));
                  item->data.reset();
                  item->u = uncertaintyOf(item->frame, p.entropy, maxBits, blockSize);
                } catch (const CancelledError&) {
                  throw;
                } catch (const Error&) {
                }
                return item;
              }) &
          tbb::make_filter<std::shared_ptr<Item>, void>(tbb::filter_mode::serial_in_order, [&](std::shared_ptr<Item> item) {
            if (item->u) out.push_back(*item->u);
            job.report(++done, total, "ranking frames by uncertainty");
          }));
  std::stable_sort(out.begin(), out.end(),
                   [](const FrameUncertainty& a, const FrameUncertainty& b) { return a.meanEntropyBits > b.meanEntropyBits; });
  return out;
}

}  // namespace tof::forest

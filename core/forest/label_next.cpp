#include "core/forest/label_next.h"

#include <algorithm>
#include <cmath>

#include "core/error/errors.h"
#include "core/features/frame_features.h"
#include "core/forest/pixel_forest.h"
#include "core/io/recording.h"

namespace tof::forest {

std::vector<FrameUncertainty> rankFramesForLabelling(const PixelModel& model, const RecordingReader& reader,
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
  std::vector<FrameUncertainty> out;
  for (size_t k = 0; k < frames.size(); ++k) {
    job.checkCancelled();
    job.report(static_cast<long>(k), static_cast<long>(frames.size()), "ranking frames by uncertainty");
    PixelPrediction p;
    try {
      p = predictFrame(model, features::prepareFrame(reader.readFrame(frames[k]), reader.rig(), model.spec, model.preprocess, job));
    } catch (const CancelledError&) {
      throw;
    } catch (const Error&) {
      continue;  // a broken frame is reported where it is shown; the ranking goes on without it
    }
    FrameUncertainty u;
    u.frame = frames[k];
    const cv::Mat& e = p.entropy;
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
    if (count == 0) continue;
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
    out.push_back(u);
  }
  job.report(static_cast<long>(frames.size()), static_cast<long>(frames.size()), "ranking frames by uncertainty");
  std::stable_sort(out.begin(), out.end(),
                   [](const FrameUncertainty& a, const FrameUncertainty& b) { return a.meanEntropyBits > b.meanEntropyBits; });
  return out;
}

}  // namespace tof::forest

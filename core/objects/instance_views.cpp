#include "core/objects/instance_views.h"

#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/synth/instance_truth.h"

namespace tof::objects {

std::vector<LabelledObject> instanceTruthViews(const std::string& folder, const LabelledViewsOptions& o, const JobControl& job,
                                               std::map<std::string, int>& skipped) {
  const io::RecordingReader reader(folder);
  const auto index = synth::readInstanceIndex(folder);
  const int n = reader.frameCount();
  if (static_cast<int>(index.size()) != n)
    throw BadInputError(folder, "instances.json lists " + std::to_string(index.size()) + " frames, the recording has " + std::to_string(n));
  const int minPixels = o.segmentation.minPoints;
  std::vector<LabelledObject> views;
  for (int i = 0; i < n; ++i) {
    job.checkCancelled();
    const io::Frame f = reader.readFrame(i);
    const cv::Mat instances = synth::readInstanceMask(folder, i, f.depth.cols, f.depth.rows);
    FrameObjects segmented;
    if (o.objects == ViewObjects::Segment) segmented = segmentObjects(f, reader.rig(), o.segmentation);
    for (const synth::TruthInstance& t : index[static_cast<size_t>(i)]) {
      const cv::Mat truth = instances == t.id;
      if (cv::countNonZero(truth) < minPixels) {
        ++skipped["fewer than " + std::to_string(minPixels) + " truth pixels in view"];
        continue;
      }
      LabelledObject v;
      if (o.objects == ViewObjects::Truth) {
        v.object = objectFromTruthMask(f, reader.rig(), truth, o.segmentation);
        if (v.object.pixelCount == 0) {
          ++skipped["no valid depth on the truth mask"];
          continue;
        }
      } else {
        int best = -1, bestOverlap = 0;
        for (size_t k = 0; k < segmented.objects.size(); ++k) {
          const auto& ob = segmented.objects[k];
          const int overlap = cv::countNonZero(ob.mask & truth(ob.box));
          if (overlap > bestOverlap) bestOverlap = overlap, best = static_cast<int>(k);
        }
        if (best < 0 || bestOverlap * 2 < segmented.objects[static_cast<size_t>(best)].pixelCount) {
          ++skipped["no segmented object lies mostly on the truth mask"];
          continue;
        }
        v.object = segmented.objects[static_cast<size_t>(best)];
      }
      v.className = t.className;
      v.instance = t.className + "_" + std::to_string(t.instance + 1);
      v.view = "frame " + std::to_string(i) + " object " + std::to_string(t.id);
      v.sequence = folder;
      v.frame = i;
      views.push_back(std::move(v));
    }
    job.report(i + 1, n, "frame " + std::to_string(i + 1) + " of " + std::to_string(n));
  }
  return views;
}

}  // namespace tof::objects

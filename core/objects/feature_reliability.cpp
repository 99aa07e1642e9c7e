#include "core/objects/feature_reliability.h"

#include <algorithm>

#include "core/error/errors.h"

namespace tof::objects {

FeatureReliability::FeatureReliability(std::vector<DescriptorKind> modelKinds)
    : kinds(std::move(modelKinds)), kept(kinds.size(), 0), dropped(kinds.size(), 0), meanReliability(kinds.size(), 0.0) {}

void FeatureReliability::add(const ObjectPrediction& p) {
  ++predictions;
  for (size_t k = 0; k < kinds.size(); ++k) {
    const bool drop = std::find(p.dropped.begin(), p.dropped.end(), kinds[k]) != p.dropped.end();
    const bool use = std::find(p.used.begin(), p.used.end(), kinds[k]) != p.used.end();
    dropped[k] += drop;
    kept[k] += use && !drop;
    const double r = k < p.reliability.size() ? p.reliability[k] : 0.0;
    meanReliability[k] += (r - meanReliability[k]) / predictions;  // running mean
  }
}

FeatureReliability featureReliability(const ObjectClassifier& knn, const io::RecordingReader& reader, const SegmentationSettings& settings,
                                      const JobControl& job) {
  if (knn.kind() != ObjectClassifierKind::Knn)
    throw InvalidArgumentError("feature reliability needs a k-NN model (seed 001's reliability test); this one is a " +
                               objectClassifierName(knn.kind()) + ", which drops no feature");
  FeatureReliability out(knn.kinds());
  int empty = 0;
  const int n = reader.frameCount();
  for (int i = 0; i < n; ++i) {
    job.checkCancelled();
    FrameObjects found;
    try {
      found = segmentObjects(reader.readFrame(i), reader.rig(), settings, JobControl{nullptr, job.cancel});
    } catch (const InvalidArgumentError& e) {
      throw BadInputError(reader.folder() + " frame " + std::to_string(i), e.what());
    }
    FeatureReliability::Frame f;
    f.index = i;
    f.dropped.assign(out.kinds.size(), 0);
    for (const SegmentedObject& o : found.objects) {
      job.checkCancelled();
      const ObjectPrediction p = knn.classify(o);
      out.add(p);
      ++f.objects;
      for (size_t k = 0; k < out.kinds.size(); ++k)
        f.dropped[k] += std::find(p.dropped.begin(), p.dropped.end(), out.kinds[k]) != p.dropped.end();
    }
    empty += f.objects == 0;
    out.frames.push_back(std::move(f));
    job.report(i + 1, n, "frame " + std::to_string(i + 1) + " of " + std::to_string(n));
  }
  if (empty) out.note = std::to_string(empty) + " of " + std::to_string(n) + " frame(s) without objects";
  return out;
}

}  // namespace tof::objects

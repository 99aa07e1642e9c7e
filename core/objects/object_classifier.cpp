#include "core/objects/object_classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/error/errors.h"

namespace tof::objects {

std::string objectClassifierName(ObjectClassifierKind k) { return k == ObjectClassifierKind::Knn ? "knn" : "forest"; }

ObjectClassifierKind parseObjectClassifierKind(const std::string& s) {
  if (s == "knn") return ObjectClassifierKind::Knn;
  if (s == "forest") return ObjectClassifierKind::Forest;
  throw InvalidArgumentError("unknown object classifier '" + s + "' (knn, forest)");
}

void KnnSettings::validate() const {
  if (k < 1 || k > 1000) throw InvalidArgumentError("k-NN: k must be 1..1000, not " + std::to_string(k));
  if (!(lambdaScale > 0) || !std::isfinite(lambdaScale)) throw InvalidArgumentError("k-NN: lambdaScale must be positive");
  if (!(reliabilityThreshold >= 0 && reliabilityThreshold <= 1))
    throw InvalidArgumentError("k-NN: the reliability threshold must be in [0, 1], not " + std::to_string(reliabilityThreshold));
  if (maxPairs < 1) throw InvalidArgumentError("k-NN: maxPairs must be at least 1");
}

forest::ForestSettings defaultObjectForestSettings() {
  forest::ForestSettings s;
  s.trees = 100;
  s.maxDepth = 20;
  s.sampleFraction = 0.632;
  s.candidateFeatures = 0;  // sqrt(columns) at training
  s.thresholds = 10;
  s.minSamplesLeaf = 1;
  s.balanceClasses = true;
  s.seed = 1;
  return s;
}

namespace {

std::string kindList(const std::vector<DescriptorKind>& kinds) {
  const std::string s = descriptorNames(kinds);
  return s.empty() ? std::string("(none)") : s;
}

void requireTrainable(const ObjectDatabase& db) {
  if (db.entries.empty()) throw InvalidArgumentError("cannot train an object classifier on an empty database (no labelled object views)");
  if (db.kinds.empty()) throw InvalidArgumentError("cannot train an object classifier without descriptor kinds");
  int present = 0;
  for (int n : db.classCounts()) present += n > 0;
  if (present < 2)
    throw InvalidArgumentError("cannot train an object classifier on one class only (" +
                               (db.classes.empty() ? std::string("none") : db.classes[static_cast<size_t>(db.entries.front().classIndex)]) +
                               "): give views of at least two classes");
  db.validate("object database");
}

}  // namespace

double ObjectClassifier::squaredDistance(int k, const std::vector<float>& a, const std::vector<float>& b) const {
  const DescriptorKind kind = kinds_[static_cast<size_t>(k)];
  if (isHistogramDescriptor(kind)) {
    const double d = bhattacharyyaDistance(a, b);
    return d * d;
  }
  const KnnFeatureStats& st = stats_[static_cast<size_t>(k)];
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = (static_cast<double>(a[i]) - b[i]) / st.scale[i];
    sum += d * d;
  }
  return a.empty() ? 0.0 : sum / static_cast<double>(a.size());
}

ObjectClassifier ObjectClassifier::trainKnn(ObjectDatabase db, const KnnSettings& s, const JobControl& job) {
  s.validate();
  requireTrainable(db);
  ObjectClassifier c;
  c.kind_ = ObjectClassifierKind::Knn;
  c.classes_ = db.classes, c.kinds_ = db.kinds, c.settings_ = db.settings, c.codebook_ = db.codebook;
  c.knn_ = s;
  c.trainingEntries_ = static_cast<int>(db.entries.size());
  const size_t n = db.entries.size();
  c.stats_.resize(db.kinds.size());
  // Standardisation of the non-histogram kinds (over the entries with data).
  for (size_t k = 0; k < db.kinds.size(); ++k) {
    if (isHistogramDescriptor(db.kinds[k])) continue;
    const size_t len = static_cast<size_t>(descriptorLength(db.kinds[k], db.settings));
    std::vector<double> sum(len, 0), sq(len, 0);
    int m = 0;
    for (const auto& e : db.entries) {
      if (!e.available[k]) continue;
      ++m;
      for (size_t i = 0; i < len; ++i) sum[i] += e.parts[k][i], sq[i] += static_cast<double>(e.parts[k][i]) * e.parts[k][i];
    }
    KnnFeatureStats& st = c.stats_[k];
    st.mean.assign(len, 0), st.scale.assign(len, 1);
    for (size_t i = 0; i < len && m > 0; ++i) {
      const double mu = sum[i] / m, var = std::max(0.0, sq[i] / m - mu * mu), sd = std::sqrt(var);
      st.mean[i] = static_cast<float>(mu);
      st.scale[i] = sd > 1e-12 && std::isfinite(sd) ? static_cast<float>(sd) : 1.0f;
    }
  }
  // Pairs of training entries: all of them, or maxPairs seeded ones.
  std::vector<std::pair<int, int>> pairs;
  const double all = static_cast<double>(n) * (n - 1) / 2;
  if (all <= s.maxPairs) {
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
  } else {
    std::mt19937_64 rng(s.seed);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(n) - 1);
    while (static_cast<int>(pairs.size()) < s.maxPairs) {
      const int i = pick(rng), j = pick(rng);
      if (i != j) pairs.emplace_back(i, j);
    }
  }
  for (size_t k = 0; k < db.kinds.size(); ++k) {
    job.checkCancelled();
    double sum = 0, mx = 0;
    long m = 0;
    for (const auto& [i, j] : pairs) {
      const auto &a = db.entries[static_cast<size_t>(i)], &b = db.entries[static_cast<size_t>(j)];
      if (!a.available[k] || !b.available[k]) continue;
      const double d2 = c.squaredDistance(static_cast<int>(k), a.parts[k], b.parts[k]);
      sum += d2, mx = std::max(mx, d2), ++m;
    }
    KnnFeatureStats& st = c.stats_[k];
    // Fewer than one usable pair, or all pairs identical: lambda as for a mean D^2 of 1 (the
    // Bhattacharyya distance's range), so that the likelihood stays defined.
    st.meanSquaredDistance = m > 0 && sum > 0 ? sum / static_cast<double>(m) : 1.0;
    st.maxSquaredDistance = m > 0 && mx > 0 ? mx : 1.0;
    st.lambda = s.lambdaScale / st.meanSquaredDistance;
    job.report(static_cast<long>(k + 1), static_cast<long>(db.kinds.size()), "k-NN: lambda of " + descriptorName(db.kinds[k]));
  }
  c.database_ = std::move(db);
  return c;
}

ObjectClassifier ObjectClassifier::trainForest(const ObjectDatabase& db, const forest::ForestSettings& settingsIn, const JobControl& job) {
  requireTrainable(db);
  ObjectClassifier c;
  c.kind_ = ObjectClassifierKind::Forest;
  c.classes_ = db.classes, c.kinds_ = db.kinds, c.settings_ = db.settings, c.codebook_ = db.codebook;
  c.database_.classes = db.classes, c.database_.kinds = db.kinds, c.database_.settings = db.settings, c.database_.codebook = db.codebook;
  c.trainingEntries_ = static_cast<int>(db.entries.size());
  const std::vector<int> counts = db.classCounts();
  std::vector<int> toForest(counts.size(), -1);
  for (size_t i = 0; i < counts.size(); ++i)
    if (counts[i] > 0) toForest[i] = static_cast<int>(c.forestClasses_.size()), c.forestClasses_.push_back(static_cast<int>(i));
  forest::TabularData data;
  data.features = db.featureMatrix();
  for (int l : db.labels()) data.labels.push_back(toForest[static_cast<size_t>(l)]);
  data.classes = static_cast<int>(c.forestClasses_.size());
  forest::ForestSettings s = settingsIn;
  if (s.candidateFeatures <= 0) s.candidateFeatures = std::max(1, static_cast<int>(std::lround(std::sqrt(data.features.cols))));
  s.candidateFeatures = std::min(s.candidateFeatures, data.features.cols);
  s.validate();
  c.forestSettings_ = s;
  c.forest_ = forest::RandomForest::train(data, s, job);
  return c;
}

ObjectClassifier ObjectClassifier::knnFromParts(ObjectDatabase db, const KnnSettings& s, std::vector<KnnFeatureStats> stats) {
  s.validate();
  requireTrainable(db);
  if (stats.size() != db.kinds.size()) throw InvalidArgumentError("k-NN: " + std::to_string(stats.size()) + " feature statistics for " +
                                                                  std::to_string(db.kinds.size()) + " kinds");
  for (size_t k = 0; k < stats.size(); ++k) {
    const auto& st = stats[k];
    if (!(st.lambda > 0) || !std::isfinite(st.lambda) || !(st.meanSquaredDistance > 0) || !(st.maxSquaredDistance > 0) ||
        !std::isfinite(st.maxSquaredDistance))
      throw InvalidArgumentError("k-NN: the statistics of " + descriptorName(db.kinds[k]) + " are not positive and finite");
    const size_t len = static_cast<size_t>(descriptorLength(db.kinds[k], db.settings));
    if (!isHistogramDescriptor(db.kinds[k]) && (st.mean.size() != len || st.scale.size() != len))
      throw InvalidArgumentError("k-NN: the standardisation of " + descriptorName(db.kinds[k]) + " has the wrong length");
    for (float v : st.scale)
      if (!(v > 0) || !std::isfinite(v)) throw InvalidArgumentError("k-NN: a column scale of " + descriptorName(db.kinds[k]) + " is not positive");
  }
  ObjectClassifier c;
  c.kind_ = ObjectClassifierKind::Knn;
  c.classes_ = db.classes, c.kinds_ = db.kinds, c.settings_ = db.settings, c.codebook_ = db.codebook;
  c.knn_ = s;
  c.stats_ = std::move(stats);
  c.trainingEntries_ = static_cast<int>(db.entries.size());
  c.database_ = std::move(db);
  return c;
}

ObjectClassifier ObjectClassifier::forestFromParts(std::vector<std::string> classes, std::vector<DescriptorKind> kinds,
                                                   DescriptorSettings settings, Codebook codebook, forest::RandomForest forest,
                                                   forest::ForestSettings forestSettings, std::vector<int> forestClasses,
                                                   int trainingEntries) {
  settings.validate();
  int cols = 0;
  for (DescriptorKind k : kinds) cols += descriptorLength(k, settings);
  if (forest.featureCount() != cols)
    throw InvalidArgumentError("the forest reads " + std::to_string(forest.featureCount()) + " columns, the descriptors (" + kindList(kinds) +
                               ") give " + std::to_string(cols));
  if (forest.classes() != static_cast<int>(forestClasses.size()) || forestClasses.size() < 2)
    throw InvalidArgumentError("the forest's classes do not match the model's");
  for (int fc : forestClasses)
    if (fc < 0 || fc >= static_cast<int>(classes.size())) throw InvalidArgumentError("the forest names a class the model does not have");
  ObjectClassifier c;
  c.kind_ = ObjectClassifierKind::Forest;
  c.classes_ = std::move(classes), c.kinds_ = std::move(kinds), c.settings_ = settings, c.codebook_ = std::move(codebook);
  c.database_.classes = c.classes_, c.database_.kinds = c.kinds_, c.database_.settings = c.settings_, c.database_.codebook = c.codebook_;
  c.forest_ = std::move(forest);
  c.forestSettings_ = forestSettings;
  c.forestClasses_ = std::move(forestClasses);
  c.trainingEntries_ = trainingEntries;
  return c;
}

ObjectPrediction ObjectClassifier::predict(const ObjectDescription& d) const {
  if (d.kinds != kinds_)
    throw InvalidArgumentError("the descriptor set (" + kindList(d.kinds) + ") does not match the model's (" + kindList(kinds_) +
                               "): describe the objects with the model's kinds, in its order");
  std::vector<std::vector<float>> parts;
  std::vector<char> available;
  for (const auto& p : d.parts) parts.push_back(p.values), available.push_back(p.available ? 1 : 0);
  return predictParts(parts, available);
}

ObjectPrediction ObjectClassifier::classify(const SegmentedObject& object) const {
  return predict(describeAll(object, kinds_, settings_, codebook_.empty() ? nullptr : &codebook_));
}

ObjectPrediction ObjectClassifier::predictParts(const std::vector<std::vector<float>>& parts, const std::vector<char>& available) const {
  if (parts.size() != kinds_.size() || available.size() != kinds_.size())
    throw InvalidArgumentError("the query has " + std::to_string(parts.size()) + " descriptor parts, the model's descriptor set (" +
                               kindList(kinds_) + ") has " + std::to_string(kinds_.size()));
  for (size_t k = 0; k < kinds_.size(); ++k) {
    const int len = descriptorLength(kinds_[k], settings_);
    if (static_cast<int>(parts[k].size()) != len)
      throw InvalidArgumentError("the query's " + descriptorName(kinds_[k]) + " has " + std::to_string(parts[k].size()) +
                                 " values, the model's " + std::to_string(len) + " (other descriptor settings?)");
    for (float v : parts[k])
      if (!std::isfinite(v)) throw InvalidArgumentError("the query's " + descriptorName(kinds_[k]) + " holds a value that is not finite");
  }
  ObjectPrediction p = kind_ == ObjectClassifierKind::Knn ? predictKnn(parts, available) : predictForest(parts);
  if (p.classIndex >= 0) p.className = classes_[static_cast<size_t>(p.classIndex)];
  return p;
}

ObjectPrediction ObjectClassifier::predictForest(const std::vector<std::vector<float>>& parts) const {
  ObjectPrediction p;
  p.used = kinds_;
  cv::Mat row(1, forest_.featureCount(), CV_32F);
  float* r = row.ptr<float>(0);
  for (const auto& part : parts) r = std::copy(part.begin(), part.end(), r);
  const cv::Mat post = forest_.predict(row);
  p.posterior.assign(classes_.size(), 0.0f);
  double sum = 0;
  for (int c = 0; c < post.cols; ++c) {
    const float v = post.at<float>(0, c);
    if (std::isfinite(v) && v > 0) p.posterior[static_cast<size_t>(forestClasses_[static_cast<size_t>(c)])] = v, sum += v;
  }
  if (!(sum > 0)) {  // cannot happen with a trained forest; stay finite regardless
    for (int c : forestClasses_) p.posterior[static_cast<size_t>(c)] = 1.0f / static_cast<float>(forestClasses_.size());
    sum = 1;
  }
  for (float& v : p.posterior) v = static_cast<float>(v / sum);
  p.classIndex = static_cast<int>(std::max_element(p.posterior.begin(), p.posterior.end()) - p.posterior.begin());
  p.confidence = p.posterior[static_cast<size_t>(p.classIndex)];
  return p;
}

ObjectPrediction ObjectClassifier::predictKnn(const std::vector<std::vector<float>>& parts, const std::vector<char>& available) const {
  const auto& entries = database_.entries;
  const size_t n = entries.size(), K = kinds_.size();
  ObjectPrediction p;
  p.reliability.assign(K, 0.0f);
  // -lambda D^2 per kind and entry.
  std::vector<std::vector<double>> logP(K, std::vector<double>(n, 0));
  std::vector<char> keep(K, 0);
  std::string why;
  int best = -1;
  double bestR = -1;
  for (size_t k = 0; k < K; ++k) {
    const KnnFeatureStats& st = stats_[k];
    double maxLog = -std::numeric_limits<double>::infinity();
    for (size_t r = 0; r < n; ++r) {
      const double d2 = entries[r].available[k] && available[k] ? squaredDistance(static_cast<int>(k), parts[k], entries[r].parts[k])
                                                                : st.maxSquaredDistance;
      logP[k][r] = -st.lambda * d2;
      if (entries[r].available[k]) maxLog = std::max(maxLog, logP[k][r]);
    }
    const double R = available[k] && std::isfinite(maxLog) ? std::exp(maxLog) : 0.0;
    p.reliability[k] = static_cast<float>(R);
    if (!available[k]) {
      why += descriptorName(kinds_[k]) + ": the object lacks its data; ";
    } else if (R < knn_.reliabilityThreshold) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s: best likelihood %.3g below the reliability threshold %.3g; ", descriptorName(kinds_[k]).c_str(), R,
                    knn_.reliabilityThreshold);
      why += buf;
    } else {
      keep[k] = 1;
    }
    if (available[k] && R > bestR) bestR = R, best = static_cast<int>(k);
  }
  if (std::none_of(keep.begin(), keep.end(), [](char c) { return c != 0; })) {
    if (best < 0) best = 0;  // no part has data: rank by the first kind's stand-in (all equal)
    keep[static_cast<size_t>(best)] = 1;
    why += "every feature failed: kept the most reliable one, " + descriptorName(kinds_[static_cast<size_t>(best)]) + "; ";
  }
  for (size_t k = 0; k < K; ++k) (keep[k] ? p.used : p.dropped).push_back(kinds_[k]);
  if (!why.empty()) why.resize(why.size() - 2);
  p.note = why;
  std::vector<double> logL(n, 0);
  for (size_t r = 0; r < n; ++r)
    for (size_t k = 0; k < K; ++k)
      if (keep[k]) logL[r] += logP[k][r];
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const size_t k = std::min(static_cast<size_t>(knn_.k), n);
  std::partial_sort(order.begin(), order.begin() + static_cast<long>(k), order.end(), [&](int a, int b) {
    return logL[static_cast<size_t>(a)] != logL[static_cast<size_t>(b)] ? logL[static_cast<size_t>(a)] > logL[static_cast<size_t>(b)] : a < b;
  });
  p.nearest = order[0];
  const double top = logL[static_cast<size_t>(order[0])];
  std::vector<double> post(classes_.size(), 0);
  double sum = 0;
  for (size_t i = 0; i < k; ++i) {
    const int r = order[i];
    const double w = std::exp(logL[static_cast<size_t>(r)] - top);  // 1 for the nearest
    post[static_cast<size_t>(entries[static_cast<size_t>(r)].classIndex)] += w;
    sum += w;
  }
  p.posterior.resize(classes_.size());
  for (size_t c = 0; c < post.size(); ++c) p.posterior[c] = static_cast<float>(post[c] / sum);
  p.classIndex = static_cast<int>(std::max_element(p.posterior.begin(), p.posterior.end()) - p.posterior.begin());
  // A tie between classes goes to the class of the nearest entry.
  if (p.posterior[static_cast<size_t>(entries[static_cast<size_t>(order[0])].classIndex)] == p.posterior[static_cast<size_t>(p.classIndex)])
    p.classIndex = entries[static_cast<size_t>(order[0])].classIndex;
  p.confidence = p.posterior[static_cast<size_t>(p.classIndex)];
  return p;
}

}  // namespace tof::objects

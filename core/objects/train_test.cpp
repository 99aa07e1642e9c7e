#include "core/objects/train_test.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/error/errors.h"

namespace tof::objects {

CrossvalResult trainTestEvaluate(const ObjectDatabase& train, const ObjectDatabase& test, const CrossvalSettings& s, const JobControl& job) {
  if (train.entries.empty()) throw InvalidArgumentError("train/test evaluation: no training views");
  if (test.entries.empty()) throw InvalidArgumentError("train/test evaluation: no test views");
  if (s.sets.empty() || s.classifiers.empty()) throw InvalidArgumentError("train/test evaluation needs descriptor sets and classifiers");
  s.knn.validate();
  int present = 0;
  for (int c : train.classCounts()) present += c > 0;
  if (present < 2) throw InvalidArgumentError("train/test evaluation: the training views hold fewer than two classes");
  CrossvalResult r;
  r.plan.folds = 1;
  r.plan.groups = 1;
  r.plan.foldOf.assign(train.entries.size(), 0);
  r.plan.note = "trained on " + std::to_string(train.entries.size()) + " views (" + std::to_string(train.instanceCount()) +
                " instances), tested on " + std::to_string(test.entries.size()) + " other views (" + std::to_string(test.instanceCount()) +
                " instances)";
  r.classes = train.classes;
  r.objects = static_cast<int>(test.entries.size());
  r.instances = test.instanceCount();
  r.sets = s.sets;
  r.classifiers = s.classifiers;
  const long total = static_cast<long>(s.sets.size() * s.classifiers.size());
  long done = 0;
  JobControl quiet;
  quiet.cancel = job.cancel;
  for (const DescriptorSet& set : s.sets) {
    const ObjectDatabase trainSub = train.withKinds(set.kinds), testSub = test.withKinds(set.kinds);
    for (ObjectClassifierKind ck : s.classifiers) {
      job.checkCancelled();
      const auto t0 = std::chrono::steady_clock::now();
      CrossvalCell cell;
      cell.set = set.name;
      cell.classifier = ck;
      cell.droppedPerKind.assign(set.kinds.size(), 0);
      const ObjectClassifier c = ck == ObjectClassifierKind::Knn ? ObjectClassifier::trainKnn(trainSub, s.knn, quiet)
                                                                 : ObjectClassifier::trainForest(trainSub, s.forest, quiet);
      for (const ObjectEntry& e : testSub.entries) {
        const ObjectPrediction p = c.predictParts(e.parts, e.available);
        cell.add(e.classIndex, p.className == test.classes[static_cast<size_t>(e.classIndex)], p.dropped, set.kinds);
      }
      cell.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      cell.score();
      r.cells.push_back(cell);
      job.report(++done, total, set.name + " / " + objectClassifierName(ck));
    }
  }
  return r;
}

std::string formatTrainTestTable(const std::vector<std::string>& testNames, const std::vector<CrossvalResult>& results) {
  if (results.empty()) return {};
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-12s", "Accuracy(%)");
  out += buf;
  for (size_t t = 0; t < results.size(); ++t)
    for (auto c : results[t].classifiers) {
      const std::string head = (t < testNames.size() ? testNames[t] : "test " + std::to_string(t + 1)) + ":" + objectClassifierName(c);
      std::snprintf(buf, sizeof buf, " %14s", head.c_str()), out += buf;
    }
  out += "\n";
  const CrossvalResult& first = results.front();
  for (size_t si = 0; si < first.sets.size(); ++si) {
    std::snprintf(buf, sizeof buf, "%-12s", first.sets[si].name.c_str());
    out += buf;
    for (const CrossvalResult& r : results)
      for (size_t ci = 0; ci < r.classifiers.size(); ++ci)
        std::snprintf(buf, sizeof buf, " %14.2f", 100 * r.cell(si, ci).accuracy), out += buf;
    out += "\n";
  }
  for (size_t t = 0; t < results.size(); ++t)
    out += (t < testNames.size() ? testNames[t] : "test " + std::to_string(t + 1)) + ": " + results[t].plan.note + "\n";
  return out;
}

}  // namespace tof::objects

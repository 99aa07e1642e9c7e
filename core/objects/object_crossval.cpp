#include "core/objects/object_crossval.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <tbb/parallel_for.h>

#include "core/error/errors.h"

namespace tof::objects {

void CrossvalCell::add(int classIndex, bool ok, const std::vector<DescriptorKind>& dropped, const std::vector<DescriptorKind>& setKinds) {
  const auto c = static_cast<size_t>(classIndex);
  if (perClassTotal.size() <= c) perClassTotal.resize(c + 1, 0), perClassCorrect.resize(c + 1, 0);
  correct += ok;
  ++total;
  ++perClassTotal[c];
  perClassCorrect[c] += ok;
  droppedPerKind.resize(setKinds.size(), 0);
  for (DescriptorKind d : dropped)
    for (size_t k = 0; k < setKinds.size(); ++k)
      if (setKinds[k] == d) ++droppedPerKind[k];
}

void CrossvalCell::addPrediction(int truth, const ObjectPrediction& p, const std::vector<DescriptorKind>& setKinds, size_t classes) {
  add(truth, p.classIndex == truth, p.dropped, setKinds);
  if (confusion.size() != classes * classes) confusion.assign(classes * classes, 0);
  if (p.classIndex < 0 || static_cast<size_t>(p.classIndex) >= classes)
    ++undecided;
  else
    ++confusion[static_cast<size_t>(truth) * classes + static_cast<size_t>(p.classIndex)];
  if (p.reliability.size() == setKinds.size()) {
    reliabilitySum_.resize(setKinds.size(), 0.0);
    meanReliability.resize(setKinds.size(), 0.0);
    for (size_t k = 0; k < setKinds.size(); ++k) {
      reliabilitySum_[k] += p.reliability[k];
      meanReliability[k] = reliabilitySum_[k] / total;
    }
  }
}

void CrossvalCell::score() {
  accuracy = total ? static_cast<double>(correct) / total : 0.0;
  double sum = 0;
  int classes = 0;
  for (size_t c = 0; c < perClassTotal.size(); ++c)
    if (perClassTotal[c] > 0) sum += static_cast<double>(perClassCorrect[c]) / perClassTotal[c], ++classes;
  classAverage = classes ? sum / classes : 0.0;
}

std::string foldGroupingName(FoldGrouping g) {
  switch (g) {
    case FoldGrouping::Instance: return "instance";
    case FoldGrouping::View: return "view";
    case FoldGrouping::FrameRange: return "frame-range";
  }
  return "?";
}

FoldGrouping parseFoldGrouping(const std::string& s) {
  if (s == "instance") return FoldGrouping::Instance;
  if (s == "view") return FoldGrouping::View;
  if (s == "frame-range") return FoldGrouping::FrameRange;
  throw InvalidArgumentError("unknown fold grouping '" + s + "' (instance, view, frame-range)");
}

namespace {

/// Each sequence's distinct frames in order, cut into `folds` contiguous blocks.
FoldPlan frameRangeFolds(const ObjectDatabase& db, int folds) {
  std::map<std::string, std::set<int>> framesOf;
  for (const auto& e : db.entries) {
    if (e.frame < 0)
      throw InvalidArgumentError("folds by frame range need the frame of every view; '" + e.view +
                                 "' has none (use folds by instance or by view)");
    framesOf[e.sequence].insert(e.frame);
  }
  std::map<std::pair<std::string, int>, int> blockOf;  // (sequence, frame) -> fold
  FoldPlan plan;
  plan.folds = folds;
  int fewest = -1;
  for (const auto& [sequence, frames] : framesOf) {
    const long n = static_cast<long>(frames.size());
    long rank = 0;
    std::set<int> used;
    for (int frame : frames) {
      const int b = static_cast<int>(rank++ * folds / n);
      blockOf[{sequence, frame}] = b;
      used.insert(b);
    }
    plan.groups += static_cast<int>(used.size());
    fewest = fewest < 0 ? static_cast<int>(n) : std::min(fewest, static_cast<int>(n));
  }
  if (plan.groups < 2) throw InvalidArgumentError("cross-validation by frame range needs views from at least two frames");
  if (fewest < folds)
    plan.note = "a sequence has " + std::to_string(fewest) + " frames < " + std::to_string(folds) + " folds: some folds miss its frames";
  plan.foldOf.reserve(db.entries.size());
  for (const auto& e : db.entries) plan.foldOf.push_back(blockOf.at({e.sequence, e.frame}));
  char buf[128];
  std::snprintf(buf, sizeof buf, "%zu sequence(s) in %d contiguous frame blocks", framesOf.size(), plan.groups);
  plan.note = plan.note.empty() ? buf : std::string(buf) + "; " + plan.note;
  return plan;
}

}  // namespace

FoldPlan assignFolds(const ObjectDatabase& db, int folds, FoldGrouping grouping, std::uint64_t seed) {
  if (folds < 2) throw InvalidArgumentError("cross-validation needs at least 2 folds, not " + std::to_string(folds));
  if (grouping == FoldGrouping::FrameRange) return frameRangeFolds(db, folds);
  // Groups in first-seen order, each with its class.
  std::map<std::string, int> groupIndex;
  std::vector<int> groupOf(db.entries.size()), groupClass;
  for (size_t i = 0; i < db.entries.size(); ++i) {
    const auto& e = db.entries[i];
    const std::string key = std::to_string(e.classIndex) + "/" + e.instance + (grouping == FoldGrouping::View ? "/" + e.view + "#" + std::to_string(i) : "");
    auto [it, fresh] = groupIndex.emplace(key, static_cast<int>(groupClass.size()));
    if (fresh) groupClass.push_back(e.classIndex);
    groupOf[i] = it->second;
  }
  const int groups = static_cast<int>(groupClass.size());
  const std::string what = grouping == FoldGrouping::Instance ? "instances" : "views";
  if (groups < 2) throw InvalidArgumentError("cross-validation needs at least two " + what + ", the data has " + std::to_string(groups));
  FoldPlan plan;
  plan.groups = groups;
  std::vector<int> order(static_cast<size_t>(groups));
  for (int g = 0; g < groups; ++g) order[static_cast<size_t>(g)] = g;
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return groupClass[static_cast<size_t>(a)] < groupClass[static_cast<size_t>(b)]; });
  std::vector<int> foldOfGroup(static_cast<size_t>(groups));
  if (groups < folds) {
    plan.folds = groups;
    plan.leaveOneGroupOut = true;
    plan.note = std::to_string(groups) + " " + what + " < " + std::to_string(folds) + " folds: leave-one-" +
                (grouping == FoldGrouping::Instance ? "instance" : "view") + "-out (" + std::to_string(groups) + " folds)";
  } else {
    plan.folds = folds;
  }
  for (int i = 0; i < groups; ++i) foldOfGroup[static_cast<size_t>(order[static_cast<size_t>(i)])] = i % plan.folds;
  plan.foldOf.resize(db.entries.size());
  for (size_t i = 0; i < db.entries.size(); ++i) plan.foldOf[i] = foldOfGroup[static_cast<size_t>(groupOf[i])];
  return plan;
}

std::vector<DescriptorSet> parseDescriptorSets(const std::string& text) {
  std::vector<DescriptorSet> sets;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';')) {
    if (item.empty()) continue;
    DescriptorSet s;
    const size_t eq = item.find('=');
    const std::string list = eq == std::string::npos ? item : item.substr(eq + 1);
    s.kinds = parseDescriptorKinds(list);
    if (eq != std::string::npos) {
      s.name = item.substr(0, eq);
    } else {
      for (DescriptorKind k : s.kinds) s.name += (s.name.empty() ? "" : "+") + descriptorName(k);
    }
    if (s.name.empty()) throw InvalidArgumentError("descriptor set '" + item + "' has an empty name");
    sets.push_back(std::move(s));
  }
  if (sets.empty()) throw InvalidArgumentError("no descriptor set given (e.g. \"SH=hu,shape;SCD=scd\")");
  return sets;
}

std::vector<DescriptorSet> defaultDescriptorSets() {
  return parseDescriptorSets(
      "HOD=hod;SD=sd;3D=hod,sd;2D=hs,dsift;ALL001=hod,sd,hs,dsift;"
      "SH=hu,shape;EHD=ehd;SCD=scd;SESH=scd,ehd,hu,shape;CLD58=cld;SCESH=scd,cld,ehd,hu,shape");
}

std::vector<DescriptorKind> kindsOfSets(const std::vector<DescriptorSet>& sets) {
  std::vector<DescriptorKind> kinds;
  for (DescriptorKind k : allDescriptorKinds())
    for (const auto& set : sets)
      if (std::find(set.kinds.begin(), set.kinds.end(), k) != set.kinds.end()) {
        kinds.push_back(k);
        break;
      }
  return kinds;
}

std::vector<int> trainingRows(const ObjectDatabase& db, const FoldPlan& plan, int fold, const CrossvalSettings& s) {
  // The test block's frame range per sequence (blocks are contiguous, so the range is the block).
  std::map<std::string, std::pair<int, int>> block;
  const bool gap = s.grouping == FoldGrouping::FrameRange && s.frameGap > 0;
  if (gap)
    for (size_t i = 0; i < db.entries.size(); ++i)
      if (plan.foldOf[i] == fold) {
        const auto& e = db.entries[i];
        auto [it, fresh] = block.emplace(e.sequence, std::make_pair(e.frame, e.frame));
        if (!fresh) it->second = {std::min(it->second.first, e.frame), std::max(it->second.second, e.frame)};
      }
  std::vector<int> rows;
  for (size_t i = 0; i < db.entries.size(); ++i) {
    if (plan.foldOf[i] == fold) continue;
    if (gap) {
      const auto& e = db.entries[i];
      const auto it = block.find(e.sequence);
      if (it != block.end() && e.frame >= it->second.first - s.frameGap && e.frame <= it->second.second + s.frameGap) continue;
    }
    rows.push_back(static_cast<int>(i));
  }
  return rows;
}

namespace {

bool holdsSift(const DescriptorSet& set) {
  return std::find(set.kinds.begin(), set.kinds.end(), DescriptorKind::DenseSift) != set.kinds.end();
}

/// Every set x classifier over the plan's folds. `perFold` (may be null): for each fold, the
/// database with that fold's dense SIFT parts; sets with dense SIFT read it, the others `base`.
CrossvalResult runFolds(const ObjectDatabase& base, const FoldPlan& plan, const CrossvalSettings& s, const JobControl& job,
                        const std::vector<ObjectDatabase>* perFold) {
  CrossvalResult r;
  r.plan = plan;
  r.classes = base.classes;
  r.objects = static_cast<int>(base.entries.size());
  r.instances = base.instanceCount();
  r.sets = s.sets;
  r.classifiers = s.classifiers;
  const long total = static_cast<long>(s.sets.size() * s.classifiers.size()) * r.plan.folds;
  long done = 0;
  JobControl quiet;
  quiet.cancel = job.cancel;
  std::vector<std::vector<int>> trainOf(static_cast<size_t>(plan.folds)), testOf(static_cast<size_t>(plan.folds));
  for (int f = 0; f < plan.folds; ++f) {
    trainOf[static_cast<size_t>(f)] = trainingRows(base, plan, f, s);
    for (size_t i = 0; i < base.entries.size(); ++i)
      if (plan.foldOf[i] == f) testOf[static_cast<size_t>(f)].push_back(static_cast<int>(i));
  }
  for (const DescriptorSet& set : s.sets) {
    // One sub-database for every fold, or one per fold when its dense SIFT differs by fold.
    std::vector<ObjectDatabase> subs;
    if (perFold && holdsSift(set)) {
      for (int f = 0; f < plan.folds; ++f) subs.push_back((*perFold)[static_cast<size_t>(f)].withKinds(set.kinds));
    } else {
      subs.push_back(base.withKinds(set.kinds));
    }
    for (ObjectClassifierKind ck : s.classifiers) {
      CrossvalCell cell;
      cell.set = set.name;
      cell.classifier = ck;
      cell.droppedPerKind.assign(set.kinds.size(), 0);
      const auto t0 = std::chrono::steady_clock::now();
      for (int f = 0; f < r.plan.folds; ++f) {
        job.checkCancelled();
        const ObjectDatabase& sub = subs[subs.size() == 1 ? 0 : static_cast<size_t>(f)];
        const std::vector<int>& test = testOf[static_cast<size_t>(f)];
        if (test.empty()) continue;
        const ObjectDatabase trainDb = sub.withEntries(trainOf[static_cast<size_t>(f)]);
        int present = 0;
        for (int n : trainDb.classCounts()) present += n > 0;
        if (present < 2)
          throw InvalidArgumentError("cross-validation fold " + std::to_string(f + 1) + " of " + std::to_string(r.plan.folds) +
                                     " leaves fewer than two classes to train on: give more instances per class or use folds by view");
        ObjectClassifier c;
        if (ck == ObjectClassifierKind::Knn) {
          c = ObjectClassifier::trainKnn(trainDb, s.knn, quiet);
        } else {
          forest::ForestSettings fs = s.forest;
          fs.seed = s.forest.seed + static_cast<std::uint64_t>(f);
          c = ObjectClassifier::trainForest(trainDb, fs, quiet);
        }
        for (int i : test) {
          const ObjectEntry& e = sub.entries[static_cast<size_t>(i)];
          const ObjectPrediction p = c.predictParts(e.parts, e.available);
          cell.addPrediction(e.classIndex, p, set.kinds, r.classes.size());
        }
        job.report(++done, total, set.name + " / " + objectClassifierName(ck) + ": fold " + std::to_string(f + 1) + " of " +
                                      std::to_string(r.plan.folds));
      }
      cell.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      cell.score();
      r.cells.push_back(cell);
    }
  }
  if (s.grouping == FoldGrouping::FrameRange && s.frameGap > 0)
    r.notes.push_back("training leaves out the views within " + std::to_string(s.frameGap) + " frame(s) of the test block");
  return r;
}

void checkSettings(const CrossvalSettings& s) {
  if (s.sets.empty() || s.classifiers.empty()) throw InvalidArgumentError("cross-validation needs descriptor sets and classifiers");
  s.knn.validate();
  if (s.frameGap < 0) throw InvalidArgumentError("cross-validation frame gap must be 0 or more, not " + std::to_string(s.frameGap));
}

}  // namespace

CrossvalResult crossValidate(const ObjectDatabase& database, const CrossvalSettings& s, const JobControl& job) {
  if (database.entries.empty()) throw InvalidArgumentError("cross-validation on an empty database (no labelled object views)");
  checkSettings(s);
  for (const DescriptorSet& set : s.sets) (void)database.withKinds(set.kinds);  // names a missing kind before any work
  const FoldPlan plan = assignFolds(database, s.folds, s.grouping, s.seed);
  CrossvalResult r = runFolds(database, plan, s, job, nullptr);
  if (database.kindIndex(DescriptorKind::DenseSift) >= 0)
    r.notes.insert(r.notes.begin(), "dense SIFT: one codebook for every fold, as the database holds it");
  return r;
}

std::vector<ObjectDatabase> denseSiftFoldDatabases(const std::vector<LabelledObject>& views, const ObjectDatabase& base, const FoldPlan& plan,
                                                   const DescriptorSettings& ds, const CrossvalSettings& s, const JobControl& job) {
  if (views.size() != base.entries.size() || plan.foldOf.size() != base.entries.size())
    throw InvalidArgumentError("dense SIFT per fold: " + std::to_string(views.size()) + " views, " + std::to_string(base.entries.size()) +
                               " database entries and " + std::to_string(plan.foldOf.size()) + " fold assignments must agree");
  if (base.kindIndex(DescriptorKind::DenseSift) >= 0) throw InvalidArgumentError("dense SIFT per fold: the base database already holds dense SIFT");
  // Every view's dense SIFT descriptors once; the codebooks and bags of words per fold.
  std::vector<cv::Mat> raw(views.size());
  std::atomic<long> described{0};
  tbb::parallel_for(size_t(0), views.size(), [&](size_t i) {
    if (job.cancel && job.cancel->isCancelled()) return;
    raw[i] = denseSiftDescriptors(views[i].object, ds);
    const long n = ++described;
    job.report(n, static_cast<long>(views.size()), "dense SIFT of " + std::to_string(n) + " of " + std::to_string(views.size()) + " views");
  });
  job.checkCancelled();
  std::vector<ObjectDatabase> perFold;
  for (int f = 0; f < plan.folds; ++f) {
    job.checkCancelled();
    std::vector<cv::Mat> training;
    int rows = 0;
    for (int i : trainingRows(base, plan, f, s))
      if (!raw[static_cast<size_t>(i)].empty()) training.push_back(raw[static_cast<size_t>(i)]), rows += raw[static_cast<size_t>(i)].rows;
    ObjectDatabase d = base;
    d.kinds.push_back(DescriptorKind::DenseSift);
    if (rows < 1) {
      d.codebook.words = cv::Mat::zeros(1, 128, CV_32F);
      d.codebook.seed = s.seed;
    } else {
      d.codebook = trainCodebook(training, std::min(ds.codebookWords, rows), s.seed, JobControl{nullptr, job.cancel});
    }
    d.settings.codebookWords = d.codebook.size();
    for (size_t i = 0; i < d.entries.size(); ++i) {
      const cv::Mat& m = raw[i];
      d.entries[i].parts.push_back(bagOfWords(m, d.codebook));
      d.entries[i].available.push_back(m.empty() ? 0 : 1);
    }
    perFold.push_back(std::move(d));
    job.report(f + 1, plan.folds, "dense SIFT codebook of fold " + std::to_string(f + 1) + " of " + std::to_string(plan.folds));
  }
  return perFold;
}

CrossvalResult crossValidateViews(const std::vector<LabelledObject>& views, const DescriptorSettings& ds, const CrossvalSettings& s,
                                  const JobControl& job, std::string* note) {
  if (views.empty()) throw InvalidArgumentError("cross-validation on no labelled object views");
  checkSettings(s);
  ds.validate();
  const std::vector<DescriptorKind> kinds = kindsOfSets(s.sets);
  std::vector<DescriptorKind> plain;
  for (DescriptorKind k : kinds)
    if (k != DescriptorKind::DenseSift) plain.push_back(k);
  const bool sift = plain.size() < kinds.size();
  // describeObjects needs a kind; with dense SIFT alone, Hu (cheap) stands in and is dropped.
  ObjectDatabase base = describeObjects(views, plain.empty() ? std::vector<DescriptorKind>{DescriptorKind::HuMoments} : plain, ds, nullptr,
                                        s.seed, job, note);
  if (plain.empty()) base = base.withKinds({});
  if (!sift) return crossValidate(base, s, job);
  const FoldPlan plan = assignFolds(base, s.folds, s.grouping, s.seed);

  int fewestWords = 0, mostWords = 0;
  const std::vector<ObjectDatabase> perFold = denseSiftFoldDatabases(views, base, plan, ds, s, job);
  for (const auto& d : perFold) {
    fewestWords = fewestWords ? std::min(fewestWords, d.codebook.size()) : d.codebook.size();
    mostWords = std::max(mostWords, d.codebook.size());
  }
  CrossvalResult r = runFolds(base, plan, s, job, &perFold);
  r.notes.insert(r.notes.begin(), "dense SIFT: a codebook per fold from its training views only (" +
                                      (fewestWords == mostWords ? std::to_string(mostWords)
                                                                : std::to_string(fewestWords) + "-" + std::to_string(mostWords)) +
                                      " words, seed " + std::to_string(s.seed) + ")");
  return r;
}


std::string formatCrossvalTable(const CrossvalResult& r) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-12s", "Accuracy(%)");
  out += buf;
  for (auto c : r.classifiers) std::snprintf(buf, sizeof buf, " %8s", objectClassifierName(c).c_str()), out += buf;
  out += "   kinds\n";
  for (size_t si = 0; si < r.sets.size(); ++si) {
    std::snprintf(buf, sizeof buf, "%-12s", r.sets[si].name.c_str());
    out += buf;
    for (size_t ci = 0; ci < r.classifiers.size(); ++ci) std::snprintf(buf, sizeof buf, " %8.2f", 100 * r.cell(si, ci).accuracy), out += buf;
    out += "   " + descriptorNames(r.sets[si].kinds) + "\n";
  }
  std::snprintf(buf, sizeof buf, "%d objects, %d instances, %zu classes; %d folds over %d groups", r.objects, r.instances, r.classes.size(),
                r.plan.folds, r.plan.groups);
  out += buf;
  if (!r.plan.note.empty()) out += "; " + r.plan.note;
  out += "\n";
  for (const auto& n : r.notes) out += n + "\n";
  return out;
}

std::string crossvalToJson(const CrossvalResult& r) {
  nlohmann::json cells = nlohmann::json::array();
  for (size_t si = 0; si < r.sets.size(); ++si)
    for (size_t ci = 0; ci < r.classifiers.size(); ++ci) {
      const CrossvalCell& c = r.cell(si, ci);
      nlohmann::json dropped = nlohmann::json::object();
      for (size_t k = 0; k < r.sets[si].kinds.size(); ++k) dropped[descriptorName(r.sets[si].kinds[k])] = c.droppedPerKind[k];
      // The confusion matrix: a row per true class, a column per predicted class, both in
      // `classes` order; views the classifier left undecided are only counted in "undecided".
      const size_t n = r.classes.size();
      nlohmann::json confusion = nlohmann::json::array(), perClass = nlohmann::json::array();
      for (size_t t = 0; t < n; ++t) {
        nlohmann::json row = nlohmann::json::array();
        for (size_t p = 0; p < n; ++p) row.push_back(c.confusionAt(t, p, n));
        confusion.push_back(row);
        const int correct = t < c.perClassCorrect.size() ? c.perClassCorrect[t] : 0;
        const int total = t < c.perClassTotal.size() ? c.perClassTotal[t] : 0;
        perClass.push_back({{"class", r.classes[t]}, {"correct", correct}, {"total", total},
                            {"recall", total > 0 ? nlohmann::json(static_cast<double>(correct) / total) : nlohmann::json(nullptr)}});
      }
      nlohmann::json reliability = nlohmann::json::object();  // k-NN only: the mean R_f of each kind over the test views
      for (size_t k = 0; k < c.meanReliability.size() && k < r.sets[si].kinds.size(); ++k)
        reliability[descriptorName(r.sets[si].kinds[k])] = c.meanReliability[k];
      cells.push_back({{"set", c.set}, {"kinds", descriptorNames(r.sets[si].kinds)}, {"classifier", objectClassifierName(c.classifier)},
                       {"correct", c.correct}, {"total", c.total}, {"accuracy", c.accuracy}, {"class_average", c.classAverage},
                       {"dropped", dropped}, {"seconds", c.seconds}, {"confusion", confusion}, {"undecided", c.undecided},
                       {"per_class", perClass}, {"mean_reliability", reliability}});
    }
  nlohmann::json j = {{"objects", r.objects}, {"instances", r.instances}, {"classes", r.classes},
                      {"folds", {{"count", r.plan.folds}, {"groups", r.plan.groups}, {"leave_one_group_out", r.plan.leaveOneGroupOut},
                                 {"note", r.plan.note}, {"fold_of_object", r.plan.foldOf}}},
                      {"notes", r.notes},
                      {"cells", cells}};
  return j.dump(1) + "\n";
}

std::string crossvalToCsv(const CrossvalResult& r) {
  std::string out = "set,kinds,classifier,correct,total,accuracy,class_average\n";
  char buf[512];
  for (size_t si = 0; si < r.sets.size(); ++si)
    for (size_t ci = 0; ci < r.classifiers.size(); ++ci) {
      const CrossvalCell& c = r.cell(si, ci);
      std::snprintf(buf, sizeof buf, "%s,\"%s\",%s,%d,%d,%.6f,%.6f\n", c.set.c_str(), descriptorNames(r.sets[si].kinds).c_str(),
                    objectClassifierName(c.classifier).c_str(), c.correct, c.total, c.accuracy, c.classAverage);
      out += buf;
    }
  return out;
}

}  // namespace tof::objects

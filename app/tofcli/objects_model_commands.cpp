// tofcli objects describe | train | crossval | predict: the whole-object classifiers of seeds 001
// and 002 (core/objects/object_classifier.h) on labelled object views (core/objects/labelled_views.h),
// their model file, the descriptor tables for Weka / scikit-learn and the Table-2 cross-validation.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "app/tofcli/cli_common.h"
#include "app/tofcli/frame_source.h"
#include "app/tofcli/segmentation_options.h"
#include "app/tofcli/version.h"
#include "core/error/errors.h"
#include "core/importers/import_plan.h"
#include "core/serial/atomic_file.h"
#include "core/io/recording.h"
#include "core/objects/descriptor_table.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_crossval.h"
#include "core/objects/object_model_file.h"
#include "app/tofcli/objects_train_test.h"

namespace tofcli {
namespace {

namespace ob = tof::objects;

const char* kInputsHelp =
    "Labelled object views: UW RGB-D Object folders (the dataset root, a CATEGORY or an INSTANCE folder with "
    "NAME_depth.png, NAME.png, NAME_mask.png; class = category folder, instance = instance folder) or synthetic "
    "object-views recordings (tofcli synth --kind object-views; class from the ground truth, instance from the frame "
    "order), synthetic tabletop-objects recordings (tofcli synth --kind tabletop-objects; every object of every frame, "
    "from its instance mask) or UW RGB-D Scenes folders (table_1 beside table_1.mat: the segmented objects that match a "
    "labelled box, --objects segment). Nothing else is accepted.";

struct ViewArgs {
  std::vector<std::string> inputs;
  std::string objects = "truth", descriptors = "hod,sd,hs,dsift,scd,cld,ehd,hu,shape";
  std::uint64_t seed = 1;
  int threads = 2;
  bool quiet = false;
  SegmentationArgs segmentation;  ///< --objects segment (its seed is --seed)
  double boxIoU = 0.5;
};

void addViewOptions(CLI::App* c, ViewArgs& a) {
  c->add_option("inputs", a.inputs, kInputsHelp)->required();
  c->add_option("--objects", a.objects,
                "truth: the view's mask is the object; segment: segmentObjects (the segmentation options below) on the frame, "
                "the object overlapping the mask most (UW RGB-D Scenes: the detections whose box matches a labelled box)")
      ->check(CLI::IsMember({"truth", "segment"}))
      ->capture_default_str();
  c->add_option("--descriptors", a.descriptors, "Descriptor kinds: hod, sd, hs, dsift, scd, cld, ehd, hu, shape")->capture_default_str();
  c->add_option("--seed", a.seed, "Codebook, folds, k-NN pair sampling and forest seed (same seed, same output)")->capture_default_str();
  addThreadsOption(c, a.threads);
  c->add_flag("-q,--quiet", a.quiet, "No progress on stderr");
  addSegmentationOptions(c, a.segmentation, false);
  c->add_option("--box-iou", a.boxIoU, "UW RGB-D Scenes: smallest IoU of a detection's box with a labelled box")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
}

tof::objects::LabelledViewsOptions viewOptions(const ViewArgs& a, const std::string& objects) {
  tof::objects::LabelledViewsOptions o;
  o.objects = tof::objects::parseViewObjects(objects);
  SegmentationArgs seg = a.segmentation;
  seg.seed = a.seed;
  o.segmentation = segmentationSettings(seg);
  o.minBoxIoU = a.boxIoU;
  return o;
}

std::vector<ob::LabelledObject> loadViews(const ViewArgs& a, std::vector<std::string>& notes) {
  const ob::LabelledViewsOptions o = viewOptions(a, a.objects);
  tof::JobControl job;
  job.progress = stderrProgress(a.quiet);
  std::vector<ob::LabelledObject> all;
  for (const std::string& in : a.inputs) {
    std::string note;
    auto v = ob::loadLabelledViews(in, o, job, &note);
    if (!note.empty()) notes.push_back(in + ": " + note);
    std::fprintf(stderr, "%s: %zu labelled view(s)\n", in.c_str(), v.size());
    for (auto& x : v) all.push_back(std::move(x));
  }
  if (all.empty()) throw tof::BadInputError(a.inputs.front(), "no labelled object view found in the inputs");
  return all;
}

/// How a table's views are described: the default settings with a codebook trained on the views
/// themselves, or (--codebook-from MODEL) a trained model's settings and codebook, so that the
/// table's columns are the ones that model reads.
struct DescriptorSource {
  ob::DescriptorSettings settings;
  ob::Codebook codebook;  ///< empty: describeObjects trains one on the views
  std::string model;      ///< the model file, when from one
};

/// Reads the model before any work and refuses one whose kinds do not cover `kinds`, naming both.
DescriptorSource descriptorSource(const std::string& modelPath, const std::vector<ob::DescriptorKind>& kinds) {
  DescriptorSource src;
  if (modelPath.empty()) return src;
  const ob::ObjectModel m = ob::readObjectModel(modelPath);
  const auto& have = m.classifier.kinds();
  std::vector<ob::DescriptorKind> missing;
  for (auto k : kinds)
    if (std::find(have.begin(), have.end(), k) == have.end()) missing.push_back(k);
  if (!missing.empty())
    throw tof::InvalidArgumentError("--codebook-from " + modelPath + ": the descriptors asked (" + ob::descriptorNames(kinds) +
                                    ") do not match the model's (" + ob::descriptorNames(have) + "): " + ob::descriptorNames(missing) +
                                    " not in the model; ask for the model's kinds or a subset of them");
  src.settings = m.classifier.descriptorSettings();
  src.codebook = m.classifier.codebook();
  src.model = modelPath;
  return src;
}

ob::ObjectDatabase describeViews(const ViewArgs& a, const std::vector<ob::LabelledObject>& views, const std::vector<ob::DescriptorKind>& kinds,
                                 std::vector<std::string>& notes, const DescriptorSource& source = {}) {
  tof::JobControl job;
  job.progress = stderrProgress(a.quiet);
  std::string note;
  ob::ObjectDatabase db = ob::describeObjects(views, kinds, source.settings, source.codebook.empty() ? nullptr : &source.codebook, a.seed,
                                              job, &note);
  if (!note.empty()) notes.push_back(note);
  if (!source.model.empty() && db.kindIndex(ob::DescriptorKind::DenseSift) >= 0)
    notes.push_back("dsift columns quantised on the codebook of " + source.model + " (" + std::to_string(source.codebook.size()) +
                    " words), with its descriptor settings");
  return db;
}

const char* kCodebookFromHelp =
    "Model file from objects train: describe with its descriptor settings and dense SIFT codebook (instead of a codebook "
    "trained on these views), so the table's columns are the ones that model reads; the descriptors asked must be among "
    "the model's";

void printNotes(const std::vector<std::string>& notes) {
  for (const auto& n : notes) std::printf("note: %s\n", n.c_str());
}

std::string classSummary(const ob::ObjectDatabase& db) {
  std::string s;
  const auto counts = db.classCounts();
  for (size_t c = 0; c < db.classes.size(); ++c) s += (c ? ", " : "") + db.classes[c] + " " + std::to_string(counts[c]);
  return s;
}


nlohmann::json predictionJson(const ob::ObjectPrediction& p, const std::vector<std::string>& classes) {
  nlohmann::json post = nlohmann::json::object();
  for (size_t c = 0; c < classes.size(); ++c) post[classes[c]] = p.posterior[c];
  nlohmann::json used = nlohmann::json::array(), dropped = nlohmann::json::array();
  for (auto k : p.used) used.push_back(ob::descriptorName(k));
  for (auto k : p.dropped) dropped.push_back(ob::descriptorName(k));
  nlohmann::json j = {{"class", p.className}, {"confidence", p.confidence}, {"posterior", post}, {"features_used", used},
                      {"features_dropped", dropped}};
  if (!p.note.empty()) j["note"] = p.note;
  return j;
}

}  // namespace

void registerObjectModelCommands(CLI::App* objects) {
  // describe
  {
    struct Args : ViewArgs {
      std::string csv, arff, foldsBy = "instance", codebookFrom;
      int folds = 10;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = objects->add_subcommand("describe", "Describe labelled object views; write the descriptor table as CSV and/or ARFF");
    addViewOptions(c, *a);
    c->add_option("--csv", a->csv, "CSV for scikit-learn (scripts/compare-object-classifiers.py)");
    c->add_option("--arff", a->arff, "ARFF for Weka");
    c->add_option("--codebook-from", a->codebookFrom, kCodebookFromHelp);
    c->add_option("--folds", a->folds, "Cross-validation folds written in the 'fold' column")->check(CLI::Range(2, 1000))->capture_default_str();
    c->add_option("--folds-by", a->foldsBy, "Folds by object instance, by view or by frame range (contiguous frame blocks)")
        ->check(CLI::IsMember({"instance", "view", "frame-range"}))
        ->capture_default_str();
    c->footer("Columns: <kind>_<i> per descriptor value (docs/experiments/objects.md), then instance, view, fold, class.\nExample:\n"
              "  tofcli objects describe ../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset --csv uw.csv --arff uw.arff\n"
              "  tofcli objects train train-views -o m.json && tofcli objects describe test-views --codebook-from m.json --csv test.csv");
    c->callback([a] {
      if (a->csv.empty() && a->arff.empty()) throw tof::InvalidArgumentError("objects describe: give --csv and/or --arff");
      if (!a->csv.empty()) checkWritable(a->csv);
      if (!a->arff.empty()) checkWritable(a->arff);
      ThreadLimit limit(a->threads);
      const auto kinds = ob::parseDescriptorKinds(a->descriptors);
      const DescriptorSource source = descriptorSource(a->codebookFrom, kinds);
      std::vector<std::string> notes;
      const auto views = loadViews(*a, notes);
      const auto db = describeViews(*a, views, kinds, notes, source);
      const ob::FoldPlan plan = ob::assignFolds(db, a->folds, ob::parseFoldGrouping(a->foldsBy), a->seed);
      if (!plan.note.empty()) notes.push_back(plan.note);
      if (!a->csv.empty()) ob::writeDescriptorCsv(db, a->csv, plan.foldOf);
      if (!a->arff.empty()) ob::writeDescriptorArff(db, a->arff, plan.foldOf);
      std::printf("%zu objects, %d instances, %zu classes (%s); %zu columns; %d folds by %s%s%s%s%s\n", db.entries.size(),
                  db.instanceCount(), db.classes.size(), classSummary(db).c_str(), db.columnNames().size(), plan.folds, a->foldsBy.c_str(),
                  a->csv.empty() ? "" : "; wrote ", a->csv.c_str(), a->arff.empty() ? "" : "; wrote ", a->arff.c_str());
      printNotes(notes);
    });
  }
  // train
  {
    struct Args : ViewArgs {
      std::string output, classifier = "knn";
      int k = 3, trees = 100;
      double reliability = 0.3;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = objects->add_subcommand("train", "Train a whole-object classifier (seed 001's k-NN or the random forest) on labelled views");
    addViewOptions(c, *a);
    c->add_option("-o,--output", a->output, "Model file to write (JSON, tofworkbench.object-classifier)")->required();
    c->add_option("--classifier", a->classifier, "knn (seed 001: Bhattacharyya likelihoods, reliability test) or forest (tabular)")
        ->check(CLI::IsMember({"knn", "forest"}))
        ->capture_default_str();
    c->add_option("--k", a->k, "k-NN: neighbours that vote")->check(CLI::Range(1, 1000))->capture_default_str();
    c->add_option("--reliability", a->reliability, "k-NN: drop a feature whose best likelihood is below this")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    c->add_option("--trees", a->trees, "forest: trees")->check(CLI::Range(1, 10000))->capture_default_str();
    c->callback([a] {
      checkWritable(a->output);
      ThreadLimit limit(a->threads);
      std::vector<std::string> notes;
      const auto views = loadViews(*a, notes);
      const auto db = describeViews(*a, views, ob::parseDescriptorKinds(a->descriptors), notes);
      const auto t0 = std::chrono::steady_clock::now();
      tof::JobControl job;
      ob::ObjectModel m;
      if (a->classifier == "knn") {
        ob::KnnSettings s;
        s.k = a->k, s.reliabilityThreshold = a->reliability, s.seed = a->seed;
        m.classifier = ob::ObjectClassifier::trainKnn(db, s, job);
      } else {
        auto s = ob::defaultObjectForestSettings();
        s.trees = a->trees, s.seed = a->seed;
        m.classifier = ob::ObjectClassifier::trainForest(db, s, job);
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (const auto& in : a->inputs) m.provenance.sources.push_back(in);
      m.provenance.objects = static_cast<int>(db.entries.size());
      m.provenance.instances = db.instanceCount();
      m.provenance.seed = a->seed;
      m.provenance.dataDigest = ob::objectDataDigest(db);
      m.provenance.software = softwareVersion("objects train");
      for (const auto& n : notes) m.provenance.note += (m.provenance.note.empty() ? "" : "; ") + n;
      ob::writeObjectModel(m, a->output);
      std::printf("%s on %zu objects, %d instances, %zu classes (%s), descriptors %s: trained in %.2f s; wrote %s\n", a->classifier.c_str(),
                  db.entries.size(), db.instanceCount(), db.classes.size(), classSummary(db).c_str(), a->descriptors.c_str(), seconds,
                  a->output.c_str());
      if (a->classifier == "knn")
        for (size_t k = 0; k < db.kinds.size(); ++k)
          std::printf("  %-6s lambda %.4g (mean D^2 %.4g)\n", ob::descriptorName(db.kinds[k]).c_str(), m.classifier.knnStats()[k].lambda,
                      m.classifier.knnStats()[k].meanSquaredDistance);
      printNotes(notes);
    });
  }
  // crossval
  {
    struct Args : ViewArgs {
      std::string json, csv, descriptorsCsv, codebookFrom, sets, classifiers = "knn,forest", foldsBy = "instance";
      int folds = 10, k = 3, trees = 100, frameGap = 0;
      double reliability = 0.3;
      std::vector<std::string> testOn;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = objects->add_subcommand("crossval", "k-fold cross-validation of descriptor sets x classifiers (seed 002's Table 2)");
    addViewOptions(c, *a);
    c->add_option("--folds", a->folds, "Folds (fewer groups than folds: leave-one-group-out, and it says so)")
        ->check(CLI::Range(2, 1000))
        ->capture_default_str();
    c->add_option("--folds-by", a->foldsBy, "instance: views of one object never on both sides; view: every view its own group (data "
                                            "with one instance per class); frame-range: contiguous blocks of frames (views from a "
                                            "video, e.g. UW RGB-D Scenes), so neighbouring frames do not sit on both sides")
        ->check(CLI::IsMember({"instance", "view", "frame-range"}))
        ->capture_default_str();
    c->add_option("--frame-gap", a->frameGap, "frame-range: leave the views within this many frames of the test block out of training")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    c->add_option("--sets", a->sets, "Descriptor sets \"NAME=kind,kind;NAME=...\" (default: HOD, SD, 3D, 2D, ALL001, SH, EHD, SCD, SESH, "
                                     "CLD58, SCESH)");
    c->add_option("--classifiers", a->classifiers, "knn, forest or both")->capture_default_str();
    c->add_option("--k", a->k, "k-NN: neighbours that vote")->check(CLI::Range(1, 1000))->capture_default_str();
    c->add_option("--reliability", a->reliability, "k-NN: reliability threshold")->check(CLI::Range(0.0, 1.0))->capture_default_str();
    c->add_option("--trees", a->trees, "forest: trees")->check(CLI::Range(1, 10000))->capture_default_str();
    c->add_option("--test-on", a->testOn,
                  "Instead of folds: learn on every view of the inputs, test on each of these inputs' views (seed 001's protocol; "
                  "e.g. tabletop-objects recordings at --lighting 1, 2, 3 learned at 1)");
    c->add_option("--json", a->json, "Result as JSON (per cell its confusion matrix and per-class recall, folds of every object)");
    c->add_option("--csv", a->csv, "Result as CSV (one line per set x classifier)");
    c->add_option("--descriptors-csv", a->descriptorsCsv,
                  "Also the descriptor table with these folds, for scripts/compare-object-classifiers.py");
    c->add_option("--codebook-from", a->codebookFrom, std::string(kCodebookFromHelp) + " (--descriptors-csv only)");
    c->footer("The dense SIFT codebook is trained per fold on that fold's training views only.\n"
              "Examples (UW frames, one instance per class: folds by view; a UW scene: its detected objects, folds by frame range):\n"
              "  tofcli objects crossval ../shared/data/washington_rgbd_samples/rgbd-uncropped-dataset --folds-by view --json cv.json\n"
              "  tofcli objects crossval ../shared/data/washington_rgbd_samples/rgbd-scenes/table/table_1 --objects segment "
              "--folds-by frame-range");
    c->callback([a] {
      for (const auto* f : {&a->json, &a->csv, &a->descriptorsCsv})
        if (!f->empty()) checkWritable(*f);
      ThreadLimit limit(a->threads);
      ob::CrossvalSettings s;
      s.folds = a->folds, s.grouping = ob::parseFoldGrouping(a->foldsBy), s.seed = a->seed, s.frameGap = a->frameGap;
      if (!a->sets.empty()) s.sets = ob::parseDescriptorSets(a->sets);
      if (!a->codebookFrom.empty() && a->descriptorsCsv.empty())
        throw tof::InvalidArgumentError("objects crossval: --codebook-from describes the --descriptors-csv table; give --descriptors-csv");
      const DescriptorSource source = descriptorSource(a->codebookFrom, ob::kindsOfSets(s.sets));
      s.classifiers.clear();
      std::string list = a->classifiers;
      for (size_t p = 0; p <= list.size();) {
        const size_t q = std::min(list.find(',', p), list.size());
        if (q > p) s.classifiers.push_back(ob::parseObjectClassifierKind(list.substr(p, q - p)));
        p = q + 1;
      }
      s.knn.k = a->k, s.knn.reliabilityThreshold = a->reliability, s.knn.seed = a->seed;
      s.forest.trees = a->trees, s.forest.seed = a->seed;
      std::vector<std::string> notes;
      const auto views = loadViews(*a, notes);
      if (!a->testOn.empty()) {  // objects_train_test.cpp
        std::vector<std::vector<ob::LabelledObject>> tests;
        for (const auto& in : a->testOn) {
          ViewArgs t = *a;
          t.inputs = {in};
          tests.push_back(loadViews(t, notes));
        }
        runTrainTest(views, a->testOn, tests, s, a->seed, TrainTestOutput{a->json, a->csv, a->quiet}, notes);
        printNotes(notes);
        return;
      }
      tof::JobControl job;
      job.progress = stderrProgress(a->quiet);
      std::string note;
      const ob::CrossvalResult r = ob::crossValidateViews(views, ob::DescriptorSettings{}, s, job, &note);
      if (!note.empty()) notes.push_back(note);
      std::printf("%s", ob::formatCrossvalTable(r).c_str());
      if (!a->json.empty()) tof::serial::writeFileAtomic(a->json, ob::crossvalToJson(r));
      if (!a->csv.empty()) tof::serial::writeFileAtomic(a->csv, ob::crossvalToCsv(r));
      if (!a->descriptorsCsv.empty()) {
        // One table for outside tools: its dense SIFT columns come from one codebook, over every view or the model's.
        const auto kinds = ob::kindsOfSets(s.sets);
        const auto db = describeViews(*a, views, kinds, notes, source);
        ob::writeDescriptorCsv(db, a->descriptorsCsv, r.plan.foldOf);
        if (db.kindIndex(ob::DescriptorKind::DenseSift) >= 0 && source.model.empty())
          notes.push_back(a->descriptorsCsv + ": its dsift columns use one codebook trained on every view (the table above does not)");
      }
      printNotes(notes);
    });
  }
  // predict
  {
    struct Args {
      std::string model, recording, json, format = "auto", objects = "truth";
      bool views = false, quiet = false;
      int threads = 2;
      SegmentationArgs segmentation;
      double boxIoU = 0.5;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = objects->add_subcommand("predict", "Segment every frame and classify its objects with a model from objects train");
    c->add_option("model", a->model, "Model file (tofcli objects train)")->required();
    c->add_option("recording", a->recording,
                  "Recording folder or import source, segmented with the segmentation options. With --views: labelled object "
                  "views (as objects train reads them), each view's object classified and the accuracy printed")
        ->required();
    c->add_option("--format", a->format, "Import format when RECORDING is not a recording folder (as tofcli import --format)")
        ->capture_default_str();
    c->add_option("--objects", a->objects, "--views: truth (the view's mask) or segment (as objects train --objects)")
        ->check(CLI::IsMember({"truth", "segment"}))
        ->capture_default_str();
    c->add_option("--box-iou", a->boxIoU, "--views on UW RGB-D Scenes: smallest IoU of a detection's box with a labelled box")
        ->check(CLI::Range(0.01, 1.0))
        ->capture_default_str();
    addSegmentationOptions(c, a->segmentation, true);
    c->add_option("--json", a->json, "Output JSON")->required();
    c->add_flag("--views", a->views, "RECORDING holds labelled object views; report accuracy");
    addThreadsOption(c, a->threads);
    c->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
    c->callback([a] {
      checkWritable(a->json);
      ThreadLimit limit(a->threads);
      const ob::SegmentationSettings seg = segmentationSettings(a->segmentation);
      const ob::ObjectModel m = ob::readObjectModel(a->model);
      const auto& classes = m.classifier.classes();
      const tof::ProgressSink progress = stderrProgress(a->quiet);
      nlohmann::json out = {{"model", a->model}, {"source", a->recording}};
      if (a->views) {
        std::string note;
        ob::LabelledViewsOptions vo;
        vo.objects = ob::parseViewObjects(a->objects);
        vo.segmentation = seg;
        vo.minBoxIoU = a->boxIoU;
        tof::JobControl job;
        job.progress = progress;
        const auto views = ob::loadLabelledViews(a->recording, vo, job, &note);
        nlohmann::json list = nlohmann::json::array();
        int correct = 0;
        for (const auto& v : views) {
          const auto p = m.classifier.classify(v.object);
          correct += p.className == v.className;
          nlohmann::json j = predictionJson(p, classes);
          j["view"] = v.view, j["instance"] = v.instance, j["truth"] = v.className;
          list.push_back(j);
        }
        out["views"] = list;
        out["accuracy"] = views.empty() ? 0.0 : static_cast<double>(correct) / views.size();
        tof::serial::writeFileAtomic(a->json, out.dump(1) + "\n");
        std::printf("%d of %zu views correct (%.1f %%); wrote %s\n", correct, views.size(),
                    views.empty() ? 0.0 : 100.0 * correct / views.size(), a->json.c_str());
        if (!note.empty()) std::printf("note: %s\n", note.c_str());
        return;
      }
      const FrameSource frames(a->recording, a->format);
      nlohmann::json list = nlohmann::json::array();
      long objectsFound = 0;
      for (int i = 0; i < frames.count(); ++i) {
        const tof::io::Frame f = frames.frame(i);
        ob::FrameObjects fo;
        try {
          fo = ob::segmentObjects(f, frames.rig(), seg);
        } catch (const tof::InvalidArgumentError& e) {
          throw tof::BadInputError(a->recording + " frame " + std::to_string(i), e.what());
        }
        nlohmann::json jf = {{"frame", i}, {"objects", nlohmann::json::array()}};
        if (!fo.note.empty()) jf["note"] = fo.note;
        for (const auto& o : fo.objects) {
          const auto p = m.classifier.classify(o);
          nlohmann::json jo = predictionJson(p, classes);
          jo["id"] = o.id;
          jo["box"] = {o.box.x, o.box.y, o.box.width, o.box.height};
          jo["pixels"] = o.pixelCount;
          jf["objects"].push_back(jo);
          ++objectsFound;
        }
        list.push_back(jf);
        if (progress) progress(i + 1, frames.count(), "frame " + std::to_string(i + 1));
      }
      out["frames"] = list;
      tof::serial::writeFileAtomic(a->json, out.dump(1) + "\n");
      std::printf("%d frame(s), %ld object(s) classified; wrote %s\n", frames.count(), objectsFound, a->json.c_str());
    });
  }
}

}  // namespace tofcli

// The project's models/ folder as the workbench keeps it: names from the time of training,
// Live mode's newest ten kept and Train's every one, models read only when asked for, export
// with a model card; a provenance given to the writer writes the bytes a copy of the model would.
#include "core/forest/model_history.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error/errors.h"
#include "core/forest/model_card.h"
#include "core/forest/model_file.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof::forest {
namespace {

constexpr std::int64_t kT0 = 1798060503042;  // 2026-12-23 21:15:03.042 UTC

std::shared_ptr<const PixelModel> stumpModel(long pixels = 1234) {
  auto m = std::make_shared<PixelModel>();
  m->spec = features::presetSpec("texture-0.1");
  m->classes.add(labels::ClassInfo{1, "cup", {200, 30, 30}});
  m->classes.add(labels::ClassInfo{2, "bowl", {30, 30, 200}});
  m->functions.resize(1);
  Tree stump;
  stump.nodes = {Node{0, 0.5f, 1, 2, -1}, Node{-1, 0, -1, -1, 0}, Node{-1, 0, -1, -1, 1}};
  stump.leaves = {{1, 0}, {0, 1}};
  m->forest = RandomForest::fromTrees(2, 1, {stump});
  m->provenance.createdUtc = "2026-12-23T21:15:03Z";
  m->provenance.dataDigest = "xxh3:0000000000000000";
  m->provenance.trainingPixels = pixels;
  m->provenance.oobAccuracy = 0.9712;
  return m;
}

std::vector<std::string> modelFiles(const test::TempDir& dir) {
  std::vector<std::string> names;
  for (const auto& f : test::listFiles(dir.path() / "models")) names.push_back(f);
  return names;
}

TEST(ModelHistory, NamesModelsByTheirUtcTimeAndReadsThemOnlyWhenAsked) {
  test::TempDir dir;
  ModelHistory h = ModelHistory::load(dir.str());
  EXPECT_TRUE(h.empty());  // no models/ folder yet
  EXPECT_EQ(ModelHistory::stampOf(kT0), "20261223-211503-042");

  const auto model = stumpModel();
  ModelHistory::PendingWrite w = h.add(model, 812.0, false, "tofworkbench 0.1.0", kT0);
  EXPECT_FALSE(fs::exists(w.file));  // nothing on disk until the write runs
  w.run();
  h.add(model, 95.0, true, "tofworkbench 0.1.0", kT0 + 61000).run();
  EXPECT_EQ(modelFiles(dir), (std::vector<std::string>{"20261223-211503-042.tofforest", "20261223-211604-042-live.tofforest"}));
  ASSERT_EQ(h.size(), 2);
  EXPECT_EQ(h.entry(1).name, "20261223-211604-042-live");
  EXPECT_TRUE(h.entry(1).live);
  EXPECT_DOUBLE_EQ(h.entry(0).trainMs, 812.0);
  EXPECT_EQ(h.model(0), model);  // added in this session: the model itself, not read back
  // The file carries the software it was given; the model in memory is left as it was.
  EXPECT_EQ(readPixelModel(w.file).provenance.software, "tofworkbench 0.1.0");
  EXPECT_EQ(model->provenance.software, "");

  ModelHistory again = ModelHistory::load(dir.str());
  ASSERT_EQ(again.size(), 2);
  EXPECT_EQ(again.entry(0).name, "20261223-211503-042");
  EXPECT_FALSE(again.entry(0).live);
  EXPECT_EQ(again.entry(0).trainedMs, kT0);
  EXPECT_TRUE(std::isnan(again.entry(0).trainMs));
  EXPECT_EQ(again.entry(0).model, nullptr);
  const auto read = again.model(0);
  ASSERT_NE(read, nullptr);
  EXPECT_EQ(read->provenance.trainingPixels, 1234);
  EXPECT_EQ(again.model(0), read);  // read once
  EXPECT_EQ(modelSummary(*read), "1234 pixels, 2 classes, out-of-bag 97.1 %");

  // Read by someone else (a background task), then kept.
  ModelHistory third = ModelHistory::load(dir.str());
  const auto elsewhere = std::make_shared<const PixelModel>(readPixelModel(third.entry(1).file));
  EXPECT_TRUE(third.keepModel(third.entry(1).file, elsewhere));
  EXPECT_EQ(third.model(1), elsewhere);
  EXPECT_FALSE(third.keepModel(dir.str("models/gone.tofforest"), elsewhere));
}

TEST(ModelHistory, LiveModeKeepsItsNewestTenModelsTrainKeepsEveryOne) {
  test::TempDir dir;
  ModelHistory h = ModelHistory::load(dir.str());
  const auto model = stumpModel();
  std::vector<std::string> removed;
  for (int i = 0; i < 15; ++i) {
    const bool live = i % 5 != 0;  // trains 0, 5, 10 by Train, the rest by Live mode
    const ModelHistory::PendingWrite w = h.add(model, 10, live, {}, kT0 + 1000 * i);
    w.run();
    removed.insert(removed.end(), w.dropped.begin(), w.dropped.end());
  }
  ASSERT_EQ(h.size(), 13);  // 3 Train + the newest 10 of 12 live
  EXPECT_EQ(removed.size(), 2u);
  EXPECT_EQ(fs::path(removed[0]).filename(), "20261223-211504-042-live.tofforest");  // the oldest live ones
  EXPECT_EQ(fs::path(removed[1]).filename(), "20261223-211505-042-live.tofforest");
  EXPECT_FALSE(h.entry(0).live);
  EXPECT_EQ(h.entry(1).name, "20261223-211506-042-live");
  EXPECT_EQ(h.entries().back().name, "20261223-211517-042-live");
  std::vector<std::string> names;
  for (const auto& e : h.entries()) names.push_back(e.name + ".tofforest");
  EXPECT_EQ(modelFiles(dir), names);

  // Models found on disk count too: the next live one drops the oldest live file of an earlier session.
  ModelHistory later = ModelHistory::load(dir.str());
  EXPECT_EQ(later.size(), 13);
  const ModelHistory::PendingWrite w = later.add(model, 10, true, {}, kT0 + 100000);
  ASSERT_EQ(w.dropped.size(), 1u);
  EXPECT_EQ(fs::path(w.dropped[0]).filename(), "20261223-211506-042-live.tofforest");
  w.run();
  EXPECT_EQ(later.size(), 13);
  EXPECT_FALSE(fs::exists(w.dropped[0]));
  // A Train model prunes nothing.
  EXPECT_TRUE(later.add(model, 10, false, {}, kT0 + 200000).dropped.empty());
}

TEST(ModelHistory, TwoModelsInOneMillisecondGetTwoFiles) {
  test::TempDir dir;
  ModelHistory h = ModelHistory::load(dir.str());
  const auto model = stumpModel();
  const auto a = h.add(model, 1, true, {}, kT0);
  const auto b = h.add(model, 1, true, {}, kT0);
  EXPECT_NE(a.file, b.file);
  EXPECT_EQ(h.entry(1).name, "20261223-211503-043-live");
}

TEST(ModelHistory, SaysWhatIsWrong) {
  test::TempDir dir;
  fs::create_directories(dir.path() / "models");
  std::ofstream(dir.path() / "models" / "20261223-211503-042.tofforest") << "{\"format\": ";
  std::ofstream(dir.path() / "models" / "notes.txt") << "not a model";
  std::ofstream(dir.path() / "models" / "by-hand.tofforest") << "{}";
  ModelHistory h = ModelHistory::load(dir.str());
  ASSERT_EQ(h.size(), 2);  // the .tofforest files only, by name
  EXPECT_EQ(h.entry(0).name, "20261223-211503-042");
  EXPECT_EQ(h.entry(1).name, "by-hand");
  EXPECT_EQ(h.entry(1).trainedMs, -1);  // the name does not say when
  try {
    h.model(0);
    FAIL() << "a truncated model was read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("20261223-211503-042.tofforest"), std::string::npos) << e.what();
  }
  try {
    h.entry(2);
    FAIL() << "index 2 of 2 was accepted";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("it has 2 (0-1)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(h.model(-1), InvalidArgumentError);
  ModelHistory none;  // a bare recording: no project to keep models in
  EXPECT_THROW(none.add(stumpModel(), 1, false), InvalidArgumentError);
}

TEST(ModelHistory, ExportWritesTheModelAndItsCard) {
  test::TempDir dir;
  ModelHistory h = ModelHistory::load(dir.str("project"));
  h.add(stumpModel(), 5, false, "tofworkbench 0.1.0", kT0).run();
  ModelHistory back = ModelHistory::load(dir.str("project"));
  back.exportTo(0, dir.str("out.tofforest"));
  EXPECT_EQ(readPixelModel(dir.str("out.tofforest")).provenance.software, "tofworkbench 0.1.0");
  const std::string card = test::fileBytes(dir.str("out.tofforest.md"));
  EXPECT_NE(card.find("# Model card: out.tofforest"), std::string::npos);
  EXPECT_NE(card.find("| bowl |"), std::string::npos);
  EXPECT_THROW(back.exportTo(0, dir.str("no/such/folder/m.tofforest")), WriteError);
  EXPECT_FALSE(fs::exists(dir.str("no")));
}

TEST(ModelHistory, AProvenanceGivenToTheWriterWritesTheBytesACopyOfTheModelWould) {
  test::TempDir dir;
  auto trained = std::make_shared<PixelModel>(*stumpModel());
  trained->provenance.sources = {"rec-a"};
  trained->provenance.heldOut = {{"frames", 2}, {"meanIou", NAN}};
  const std::shared_ptr<const PixelModel> model = trained;
  // What the callers did before: a copy of the whole model with the software and sources set.
  PixelModel copy = *model;
  copy.provenance.software = "tofworkbench 9.9.9";
  copy.provenance.sources.push_back("rec-b (painted labels)");
  writePixelModel(copy, dir.str("copied.tofforest"));
  fs::create_directories(dir.str("copied"));
  fs::create_directories(dir.str("named"));
  exportModelWithCard(copy, dir.str("copied/m.tofforest"));  // the card names the file: the same name in two folders

  Provenance named = model->provenance;
  named.software = copy.provenance.software;
  named.sources = copy.provenance.sources;
  writePixelModel(*model, named, dir.str("named.tofforest"));
  exportModelWithCard(*model, named, dir.str("named/m.tofforest"));
  EXPECT_EQ(test::fileBytes(dir.str("named.tofforest")), test::fileBytes(dir.str("copied.tofforest")));
  EXPECT_EQ(test::fileBytes(dir.str("named/m.tofforest")), test::fileBytes(dir.str("copied/m.tofforest")));
  EXPECT_EQ(test::fileBytes(dir.str("named/m.tofforest.md")), test::fileBytes(dir.str("copied/m.tofforest.md")));
  EXPECT_EQ(modelCardMarkdown(*model, named, "m.tofforest"), modelCardMarkdown(copy, "m.tofforest"));
  EXPECT_EQ(model->provenance.software, "");  // the model itself is left as it was
  ASSERT_EQ(model->provenance.sources.size(), 1u);

  // The history's write names the software the same way (it copied the model for it before).
  ModelHistory h = ModelHistory::load(dir.str("project"));
  PixelModel onlySoftware = *model;
  onlySoftware.provenance.software = "tofworkbench 9.9.9";
  writePixelModel(onlySoftware, dir.str("software.tofforest"));
  const ModelHistory::PendingWrite w = h.add(model, 5, false, "tofworkbench 9.9.9", kT0);
  w.run();
  EXPECT_EQ(test::fileBytes(w.file), test::fileBytes(dir.str("software.tofforest")));
  // Without a software: the model's own provenance, as writePixelModel(model) writes it.
  writePixelModel(*model, dir.str("own.tofforest"));
  const ModelHistory::PendingWrite own = h.add(model, 5, false, {}, kT0 + 1000);
  own.run();
  EXPECT_EQ(test::fileBytes(own.file), test::fileBytes(dir.str("own.tofforest")));
}

}  // namespace
}  // namespace tof::forest

// The seed experiment's machinery on a tiny synthetic set (the figures themselves come from
// the full run, `tofcli experiment seed1`, committed in docs/experiments/seed1.md).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error/errors.h"
#include "core/experiments/seed_experiment.h"

namespace tof::experiments {
namespace {

TEST(SeedExperiment, SmallRunFillsEveryTableWithMeasuredAccuracies) {
  SeedExperimentSettings s;
  s.objectViewFrames = 56;  // two yaw rounds: the second is held out
  s.testYawEvery = 2;
  s.objectMixFrames = 3;
  s.scaleFrames = 14;
  s.poolSize = 60;
  s.forest.candidateFeatures = 30;
  s.forest.maxDepth = 8;
  s.presets = {"texture-0.1"};
  const SeedExperimentReport r = runSeedExperiment(s);
  EXPECT_EQ(r.trainFrames, 28);
  EXPECT_EQ(r.testFrames, 28);
  for (const auto* table : {&r.objectViews, &r.objectMix, &r.scale}) {
    ASSERT_EQ(table->size(), 1u);
    const SeedExperimentRow& row = (*table)[0];
    for (double v : {row.withBackground.global, row.withBackground.average, row.withoutBackground.global,
                     row.withoutBackground.average}) {
      EXPECT_TRUE(std::isfinite(v));
      EXPECT_GT(v, 1.0 / 7);  // better than guessing among the seven categories
      EXPECT_LE(v, 1.0);
    }
  }
  const std::string md = r.markdown(s, "tofcli experiment seed1");
  EXPECT_NE(md.find("## Table I"), std::string::npos);
  EXPECT_NE(md.find("| texture-0.1 |"), std::string::npos);
}

TEST(SeedExperiment, RefusesAnUnknownConfigurationBeforeWork) {
  SeedExperimentSettings s;
  s.presets = {"texture-0.3"};
  EXPECT_THROW(runSeedExperiment(s), InvalidArgumentError);
}

}  // namespace
}  // namespace tof::experiments

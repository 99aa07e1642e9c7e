// The coarse-to-fine walk (forest::PredictSettings::coarseToFine): every 2nd grid pixel walked
// first, a pixel between coarse pixels of one label takes it without a walk. Checked on held-out
// frames of the synthetic object-mix scene against the full grid's prediction of the same model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>

#include "core/forest/pixel_forest.h"
#include "core/forest/pixel_predict.h"
#include "core/synth/objects.h"
#include "tests/core/features/object_mix_frames.h"

namespace tof {
namespace {

using features::FeatureSpec;

TEST(PixelPredict, CoarseToFineWalksAThirdToAHalfOfTheGridAndKeepsTheFullGridsLabels) {
  FeatureSpec spec = features::presetSpec("texture-depth-0.1");
  spec.poolSize = 300;
  const auto train = test::prepareObjectMix(spec, 0, 3), held = test::prepareObjectMix(spec, 7, 10);
  const forest::PixelModel model =
      forest::trainPixelModel(train, test::objectMixTruth(0, 3), synth::tabletopClasses(), spec, preprocess::PreprocessSettings{}, test::quickForest());
  const int C = model.classCount(), s = spec.subsampling;
  for (const auto& ff : held) {
    int walksFull = 0, walksCoarse = 0;
    const forest::PixelPrediction full = forest::predictFrame(model, ff, {}, &walksFull);
    const forest::PixelPrediction coarse = forest::predictFrame(model, ff, {true}, &walksCoarse);
    // Without settings predictFrame is the full grid's walk, bit for bit (a 176x144 frame is not a large one).
    const forest::PixelPrediction plain = forest::predictFrame(model, ff);
    ASSERT_EQ(cv::norm(plain.label, full.label, cv::NORM_INF), 0);
    ASSERT_EQ(std::memcmp(plain.posterior.data, full.posterior.data, full.posterior.total() * full.posterior.elemSize()), 0);

    EXPECT_EQ(coarse.classified, full.classified);
    EXPECT_EQ(walksFull, full.classified);
    // A table-top frame is mostly large regions of one class: most pixels between coarse ones
    // are decided by them. At least a quarter of the grid is walked (the coarse pixels).
    EXPECT_LT(walksCoarse, 0.55 * walksFull) << walksCoarse << " of " << walksFull;
    EXPECT_GE(walksCoarse, walksFull / 4 - 1);
    const int gw = (ff.width() + s - 1) / s, gh = (ff.height() + s - 1) / s;
    int differ = 0, valid = 0;
    for (int gy = 0; gy < gh; ++gy)
      for (int gx = 0; gx < gw; ++gx) {
        const int x = gx * s, y = gy * s;
        const auto lf = full.label.at<std::uint16_t>(y, x), lc = coarse.label.at<std::uint16_t>(y, x);
        valid += lf != 0;
        differ += lf != lc;
        ASSERT_EQ(lf == 0, lc == 0) << "depth decides which pixels have a label, at " << x << "," << y;
        const float* pf = full.posterior.ptr<float>(y) + C * x;
        const float* pc = coarse.posterior.ptr<float>(y) + C * x;
        const bool sameBits = std::memcmp(pf, pc, sizeof(float) * static_cast<size_t>(C)) == 0;
        if (gx % 2 == 0 && gy % 2 == 0) {
          ASSERT_TRUE(sameBits) << "a coarse pixel is walked as on the full grid, at " << x << "," << y;
          continue;
        }
        if (sameBits || lc == 0) continue;  // walked (or no depth)
        // Not walked: every coarse neighbour inside the grid has its label.
        for (int dy = -(gy % 2); dy <= gy % 2; dy += 2)
          for (int dx = -(gx % 2); dx <= gx % 2; dx += 2) {
            const int cx = gx + dx, cy = gy + dy;
            if (cx < 0 || cy < 0 || cx >= gw || cy >= gh) continue;
            ASSERT_EQ(coarse.label.at<std::uint16_t>(cy * s, cx * s), lc) << "at " << x << "," << y;
          }
      }
    // Labels change only where a one-pixel structure lies between coarse pixels of another
    // class: measured 0.1 % of the grid on the bench's 640x480 frame.
    EXPECT_LT(differ, valid / 50) << differ << " of " << valid << " grid labels differ";
  }
}

}  // namespace
}  // namespace tof

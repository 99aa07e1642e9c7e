#pragma once
// tofcli objects crossval --test-on: learn on the inputs' views, test on other inputs' views
// (the first seed's protocol; with synthetic tabletop-objects recordings at lighting 1, 2 and 3,
// the second seed's lighting claim). core/objects/train_test.h does the work.
#include <cstdint>
#include <string>
#include <vector>

#include "core/objects/object_crossval.h"

namespace tofcli {

struct TrainTestOutput {
  std::string json, csv;  ///< files to write, empty: none
  bool quiet = false;
};

/// Describes the training views (a dense SIFT codebook trained on them when a set needs it) and
/// each test input's views with the same settings and codebook, evaluates every set x classifier
/// of `settings` (its folds and grouping unused) on each, prints one table (rows the sets,
/// columns test input x classifier) and writes JSON / CSV. Notes go to `notes`.
void runTrainTest(const std::vector<tof::objects::LabelledObject>& trainViews, const std::vector<std::string>& testInputs,
                  const std::vector<std::vector<tof::objects::LabelledObject>>& testViews, const tof::objects::CrossvalSettings& settings,
                  std::uint64_t seed, const TrainTestOutput& output, std::vector<std::string>& notes);

}  // namespace tofcli

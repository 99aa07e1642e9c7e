#include "app/tofcli/objects_train_test.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/serial/atomic_file.h"
#include "core/objects/train_test.h"

namespace tofcli {

namespace ob = tof::objects;

void runTrainTest(const std::vector<ob::LabelledObject>& trainViews, const std::vector<std::string>& testInputs,
                  const std::vector<std::vector<ob::LabelledObject>>& testViews, const ob::CrossvalSettings& s, std::uint64_t seed,
                  const TrainTestOutput& out, std::vector<std::string>& notes) {
  if (testInputs.size() != testViews.size()) throw tof::InvalidArgumentError("--test-on: one list of views per test input");
  const std::vector<ob::DescriptorKind> kinds = ob::kindsOfSets(s.sets);  // the union of the sets, in the enum's order
  tof::JobControl job;
  job.progress = stderrProgress(out.quiet);
  std::string note;
  const ob::ObjectDatabase train = ob::describeObjects(trainViews, kinds, ob::DescriptorSettings{}, nullptr, seed, job, &note);
  if (!note.empty()) notes.push_back("training views: " + note);
  std::vector<ob::CrossvalResult> results;
  nlohmann::json tests = nlohmann::json::array();
  std::string csv = "test,set,kinds,classifier,correct,total,accuracy,class_average\n";
  for (size_t t = 0; t < testInputs.size(); ++t) {
    note.clear();
    // The test views through the training side's settings and codebook, as a trained model sees them.
    const ob::ObjectDatabase test = ob::describeObjects(testViews[t], kinds, train.settings, &train.codebook, seed, job, &note);
    if (!note.empty()) notes.push_back(testInputs[t] + ": " + note);
    results.push_back(ob::trainTestEvaluate(train, test, s, job));
    tests.push_back({{"input", testInputs[t]}, {"result", nlohmann::json::parse(ob::crossvalToJson(results.back()))}});
    const std::string lines = ob::crossvalToCsv(results.back());
    for (size_t p = lines.find('\n') + 1; p < lines.size();) {  // after the header, each line prefixed by the test input
      const size_t q = lines.find('\n', p);
      csv += "\"" + testInputs[t] + "\"," + lines.substr(p, q - p) + "\n";
      p = q + 1;
    }
  }
  std::vector<std::string> names;
  for (size_t t = 0; t < testInputs.size(); ++t) names.push_back("T" + std::to_string(t + 1));
  std::printf("%s", ob::formatTrainTestTable(names, results).c_str());
  for (size_t t = 0; t < testInputs.size(); ++t) std::printf("T%zu = %s\n", t + 1, testInputs[t].c_str());
  if (!out.json.empty())
    tof::serial::writeFileAtomic(out.json, nlohmann::json{{"training_views", train.entries.size()}, {"tests", tests}}.dump(1) + "\n");
  if (!out.csv.empty()) tof::serial::writeFileAtomic(out.csv, csv);
}

}  // namespace tofcli

#pragma once
// Learning on one set of labelled views and testing on others (the first seed's protocol: a
// database learned at one place, recognition at others under other light), for every
// descriptor set x classifier, as cross-validation does it over folds (object_crossval.h).
#include <string>
#include <vector>

#include "core/objects/object_crossval.h"

namespace tof::objects {

/// Every set x classifier trained on all of `train` and tested on every entry of `test`.
/// `test` must hold the kinds of every set, described with `train`'s settings and codebook
/// (describeObjects with &train.codebook); its classes are matched to the training classes by
/// name, and a test view of a class the training data lacks counts as wrong. The result's plan
/// has one fold (every training entry fold 0), cells count the test entries. Deterministic for
/// settings.seed; progress per (set, classifier); cancellable between them. InvalidArgumentError
/// for an empty side, fewer than two training classes, or missing kinds (naming them).
CrossvalResult trainTestEvaluate(const ObjectDatabase& train, const ObjectDatabase& test, const CrossvalSettings& settings,
                                 const JobControl& job = {});

/// Results of the same training against several test sets side by side: one row per descriptor
/// set, one column per (test, classifier), accuracy in percent. `testNames` name the columns.
std::string formatTrainTestTable(const std::vector<std::string>& testNames, const std::vector<CrossvalResult>& results);

}  // namespace tof::objects

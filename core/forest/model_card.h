#pragma once
// A readable summary of a model for the people who receive it: classes, features and forest
// settings, where the training data came from (and its digest), held-out figures and, when
// given, an evaluation with its confusion matrix. Markdown.
#include <string>

#include "core/evaluation/metrics.h"
#include "core/forest/pixel_forest.h"

namespace tof::forest {

/// `evaluation` may be null (no confusion matrix section then).
std::string modelCardMarkdown(const PixelModel& model, const std::string& modelFile,
                              const evaluation::ConfusionMatrix* evaluation = nullptr);
/// The card with `provenance` in place of the model's own (as writePixelModel's overload).
std::string modelCardMarkdown(const PixelModel& model, const Provenance& provenance, const std::string& modelFile,
                              const evaluation::ConfusionMatrix* evaluation = nullptr);

}  // namespace tof::forest

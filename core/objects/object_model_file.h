#pragma once
// The object classifier's model file: one versioned, self-describing JSON document
// ("tofworkbench.object-classifier", version 1), as the pixel forest's (core/forest/model_file.h):
// the classes, the descriptor kinds, settings and codebook (descriptor_json.h), the classifier
// kind with its k-NN database and statistics or its forest, and the provenance. A digest over the
// content rejects edited or corrupt files. Written atomically.
#include <string>
#include <vector>

#include "core/objects/object_classifier.h"

namespace tof::objects {

struct ObjectModelProvenance {
  std::string createdUtc;            ///< filled by writeObjectModel when empty
  std::string software;              ///< who wrote it ("tofworkbench X.Y.Z (tofcli objects train)"), set by the caller
  std::vector<std::string> sources;  ///< the inputs the views came from
  int objects = 0, instances = 0;
  std::uint64_t seed = 1;
  std::string dataDigest;            ///< XXH3 of the training feature matrix (hex)
  std::string note;                  ///< what describing said (codebook trained, parts without data)
};

struct ObjectModel {
  ObjectClassifier classifier;
  ObjectModelProvenance provenance;
};

/// XXH3 (hex) of a database's feature matrix and labels: the provenance's dataDigest.
std::string objectDataDigest(const ObjectDatabase& database);

void writeObjectModel(const ObjectModel& model, const std::string& path);
/// FileNotFoundError, UnsupportedFormatError (another format, a newer version) or BadInputError
/// naming the file and what is wrong (digest mismatch, a missing or mistyped field, a database
/// entry whose parts do not match the descriptor settings).
ObjectModel readObjectModel(const std::string& path);

}  // namespace tof::objects

#pragma once
// The labelled object database of the whole-object classifiers (issue 20, item 3): per object
// its class, instance and view, and one descriptor vector per kind (describe.h). What the k-NN
// of seed 001 searches, what the tabular forest is trained on (as the concatenated rows), what
// cross-validation splits by instance and what the ARFF / CSV export writes.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "core/objects/codebook.h"
#include "core/objects/descriptors.h"
#include "core/task/progress.h"

namespace tof::objects {

/// One object view with its truth: what the loaders of labelled views return.
struct LabelledObject {
  SegmentedObject object;
  std::string className;  ///< e.g. "apple" (UW category) or "cup" (synthetic category)
  std::string instance;   ///< e.g. "apple_1": views of one instance never sit on both sides of a fold
  std::string view;       ///< e.g. "apple_1_1_2" or "frame 17"
  std::string sequence;   ///< the recording or folder the view's frame is from (folds by frame range)
  int frame = -1;         ///< the frame's index in `sequence`, -1 when unknown
};

/// One row of the database.
struct ObjectEntry {
  int classIndex = -1;  ///< into ObjectDatabase::classes
  std::string instance, view;
  std::string sequence;  ///< LabelledObject::sequence and frame: what folds by frame range read (not saved in model files)
  int frame = -1;
  std::vector<std::vector<float>> parts;  ///< one vector per ObjectDatabase::kinds, descriptorLength() each
  std::vector<char> available;            ///< per kind: 0 when the object lacked the data (the part is zeros)
};

struct ObjectDatabase {
  std::vector<std::string> classes;     ///< sorted names; classIndex refers to these
  std::vector<DescriptorKind> kinds;    ///< the kinds of every entry's parts, in this order
  DescriptorSettings settings;
  Codebook codebook;                    ///< empty unless kinds hold DenseSift
  std::vector<ObjectEntry> entries;

  /// Index of `kind` in kinds, -1 if absent.
  int kindIndex(DescriptorKind kind) const;
  /// Number of distinct instances.
  int instanceCount() const;
  /// Entries per class (classes.size() values).
  std::vector<int> classCounts() const;
  /// Every entry's parts one after the other (entries x sum of lengths, CV_32F, finite).
  cv::Mat featureMatrix() const;
  std::vector<int> labels() const;
  /// Column names of featureMatrix() (descriptorColumnNames(kinds, settings)).
  std::vector<std::string> columnNames() const;

  /// The same entries with only `kinds` (each must be in this database: InvalidArgumentError
  /// naming the missing kinds and the ones there are).
  ObjectDatabase withKinds(const std::vector<DescriptorKind>& kinds) const;
  /// Only the entries at `rows` (classes kept as they are).
  ObjectDatabase withEntries(const std::vector<int>& rows) const;

  /// Sizes, class indices, part lengths, every value finite (BadInputError naming `where`, the
  /// entry and the kind).
  void validate(const std::string& where) const;
};

/// Describes every object with `kinds`. When kinds hold DenseSift and `codebook` is null or
/// empty, a codebook of settings.codebookWords words is trained on these objects first (seed
/// `seed`; fewer SIFT descriptors than words: the word count is lowered to what there is and
/// the note says so). Objects are described in parallel; progress per object; cancellable
/// between objects. Classes are the sorted distinct class names. `note` (if given) gets what is
/// worth saying (codebook trained, words lowered, parts without data per kind).
ObjectDatabase describeObjects(const std::vector<LabelledObject>& objects, const std::vector<DescriptorKind>& kinds,
                               const DescriptorSettings& settings, const Codebook* codebook, std::uint64_t seed,
                               const JobControl& job = {}, std::string* note = nullptr);

}  // namespace tof::objects

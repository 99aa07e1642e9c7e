#pragma once
// The models a project keeps: every forest trained in it, one file each in FOLDER/models/,
// named by the UTC time of training ("20261223-211503-042.tofforest", "-live" before the
// extension for Live mode's). Oldest first. Live mode trains after every stroke, so of its
// models only the newest kLiveModelsKept stay; Train keeps every one. Models found on disk are
// read only when asked for. The workbench's model history and `tofcli models` both use this.
// (In forest, not project: project sits below forest, features reading a project's labels.)
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/forest/pixel_forest.h"

namespace tof::forest {

class ModelHistory {
 public:
  /// Live-mode models kept on disk; older live ones are removed when a newer one is added.
  static constexpr int kLiveModelsKept = 10;

  struct Entry {
    std::string file;  ///< path in the project's models/ folder
    std::string name;  ///< file name without extension: "20261223-211503-042-live"
    bool live = false;
    /// When it was trained (milliseconds since 1970 UTC), from the file name; -1 if the name
    /// does not start with a time (a file copied in by hand).
    std::int64_t trainedMs = -1;
    /// Training time in milliseconds: known for models added in this session, NaN for ones found on disk.
    double trainMs = NAN;
    std::shared_ptr<const PixelModel> model;  ///< null until model() reads it
  };

  /// What add() leaves to do on disk, so that the caller can do it off the GUI thread, in the
  /// order models were added: touches no ModelHistory.
  struct PendingWrite {
    std::shared_ptr<const PixelModel> model;
    std::string software;  ///< provenance.software of the written file; empty: the model's own
    std::string file;
    std::vector<std::string> dropped;  ///< pruned live models' files, removed after the write
    /// Creates models/, writes the model (atomically), removes `dropped`. Throws WriteError.
    void run() const;
  };

  /// No project: an empty history that cannot add (a bare recording is open).
  ModelHistory() = default;
  /// The models in PROJECT/models (none if it does not exist), oldest first; reads no model.
  static ModelHistory load(const std::string& projectFolder);
  /// PROJECT/models.
  static std::string modelsFolder(const std::string& projectFolder);
  /// "20261223-211503-042": the name a model trained at `utcMs` gets (without "-live").
  static std::string stampOf(std::int64_t utcMs);

  const std::vector<Entry>& entries() const { return entries_; }
  int size() const { return static_cast<int>(entries_.size()); }
  bool empty() const { return entries_.empty(); }
  /// Throws InvalidArgumentError naming the valid range for an index outside it.
  const Entry& entry(int index) const;

  /// Appends a model just trained (`trainMs` long; `live`: by Live mode) and prunes live models
  /// beyond kLiveModelsKept from the list. The file is not written yet: run the returned write
  /// (it also removes the pruned files). The new entry is the last; `nowMs` (ms since 1970 UTC,
  /// -1: the clock's) names it, a millisecond later if that name is taken. `software` goes into
  /// the file's provenance. Throws InvalidArgumentError on a history without a project.
  PendingWrite add(std::shared_ptr<const PixelModel> model, double trainMs, bool live, const std::string& software = {},
                   std::int64_t nowMs = -1);

  /// The model of entry `index`, read from its file the first time (FileNotFoundError,
  /// BadInputError, UnsupportedFormatError naming the file) and kept.
  std::shared_ptr<const PixelModel> model(int index);
  /// For a model read elsewhere (readPixelModel(entry(i).file) off the GUI thread): keeps it as
  /// the model of the entry with that file. False if the history no longer has it (pruned).
  bool keepModel(const std::string& file, std::shared_ptr<const PixelModel> model);
  /// A model another writer (a sweep) has written into this history's models/ folder: it joins the
  /// list in time order (by name, as load() orders), with its model and training time. False for a
  /// file outside the folder, not there, or listed already (then its model is kept).
  bool adopt(const std::string& file, std::shared_ptr<const PixelModel> model, double trainMs);
  /// The entry of `file`, or -1.
  int indexOf(const std::string& file) const;

  /// Writes the model of entry `index` to `path` with its model card, as exportModel does.
  void exportTo(int index, const std::string& path);

 private:
  std::string folder_;  ///< PROJECT/models; empty without a project
  std::vector<Entry> entries_;
};

/// File > Export Model: `model` to `path` and its Markdown model card to `path` + ".md", both
/// written atomically (WriteError naming the file).
void exportModelWithCard(const PixelModel& model, const std::string& path);
/// The same with `provenance` in place of the model's own (writePixelModel's overload): what
/// File > Export Model writes, naming the workbench and the recording without copying the forest.
void exportModelWithCard(const PixelModel& model, const Provenance& provenance, const std::string& path);

/// One line about a model for a list: "12345 pixels, 3 classes, out-of-bag 97.1 %".
std::string modelSummary(const PixelModel& model);

}  // namespace tof::forest

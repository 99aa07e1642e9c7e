#include "core/forest/model_history.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <sstream>

#include "core/error/errors.h"
#include "core/forest/model_card.h"
#include "core/forest/model_file.h"
#include "core/serial/atomic_file.h"

namespace fs = std::filesystem;

namespace tof::forest {
namespace {

constexpr const char* kExtension = ".tofforest";
constexpr const char* kLiveSuffix = "-live";

std::int64_t nowUtcMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

/// The time a name starts with ("yyyyMMdd-HHmmss-zzz"), -1 if it does not.
std::int64_t parseStamp(const std::string& name) {
  int y, mo, d, h, mi, s, ms, end = 0;
  if (name.size() < 19 || std::sscanf(name.c_str(), "%4d%2d%2d-%2d%2d%2d-%3d%n", &y, &mo, &d, &h, &mi, &s, &ms, &end) != 7 || end != 19)
    return -1;
  std::tm t{};
  t.tm_year = y - 1900;
  t.tm_mon = mo - 1;
  t.tm_mday = d;
  t.tm_hour = h;
  t.tm_min = mi;
  t.tm_sec = s;
  const std::time_t secs = ::timegm(&t);
  return secs < 0 ? -1 : static_cast<std::int64_t>(secs) * 1000 + ms;
}

bool isLiveName(const std::string& stem) { return stem.find(kLiveSuffix) != std::string::npos; }

/// The entry of a model file of the folder, as its name describes it (no model read).
ModelHistory::Entry entryOf(const std::string& file) {
  ModelHistory::Entry e;
  e.file = file;
  e.name = fs::path(file).stem().string();
  e.live = isLiveName(e.name);
  e.trainedMs = parseStamp(e.name);
  return e;
}

}  // namespace

void ModelHistory::PendingWrite::run() const {
  std::error_code ec;
  fs::create_directories(fs::path(file).parent_path(), ec);
  if (ec) throw WriteError(fs::path(file).parent_path().string(), "cannot create the models folder: " + ec.message());
  if (software.empty()) {
    writePixelModel(*model, file);
  } else {
    Provenance named = model->provenance;  // the provenance only: the forest is not copied
    named.software = software;
    writePixelModel(*model, named, file);
  }
  for (const auto& f : dropped) fs::remove(f, ec);  // one left behind is listed again next time: harmless
}

std::string ModelHistory::modelsFolder(const std::string& projectFolder) { return (fs::path(projectFolder) / "models").string(); }

std::string ModelHistory::stampOf(std::int64_t utcMs) {
  const std::time_t secs = static_cast<std::time_t>(utcMs / 1000);
  std::tm t{};
  ::gmtime_r(&secs, &t);
  char text[64];  // room for any int the compiler can imagine in each field
  std::snprintf(text, sizeof text, "%04d%02d%02d-%02d%02d%02d-%03d", t.tm_year + 1900, t.tm_mon + 1, t.tm_mday, t.tm_hour, t.tm_min,
                t.tm_sec, static_cast<int>(utcMs % 1000));
  return text;
}

ModelHistory ModelHistory::load(const std::string& projectFolder) {
  ModelHistory h;
  h.folder_ = modelsFolder(projectFolder);
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(h.folder_, ec))
    if (e.path().extension() == kExtension) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());  // names start with the time of training
  for (const auto& f : files) h.entries_.push_back(entryOf(f));
  return h;
}

const ModelHistory::Entry& ModelHistory::entry(int index) const {
  if (index < 0 || index >= size()) {
    std::ostringstream s;
    s << "model " << index << " is not in the history: ";
    if (entries_.empty())
      s << "it has no models";
    else
      s << "it has " << size() << " (0-" << size() - 1 << ")";
    throw InvalidArgumentError(s.str());
  }
  return entries_[static_cast<size_t>(index)];
}

ModelHistory::PendingWrite ModelHistory::add(std::shared_ptr<const PixelModel> model, double trainMs, bool live,
                                             const std::string& software, std::int64_t nowMs) {
  if (folder_.empty()) throw InvalidArgumentError("models are kept in a project; no project is open");
  if (!model) throw InvalidArgumentError("no model to add to the history");
  std::int64_t ms = nowMs < 0 ? nowUtcMs() : nowMs;
  const auto taken = [&](const std::string& stem) {
    return std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.name == stem; });
  };
  while (taken(stampOf(ms) + (live ? kLiveSuffix : ""))) ++ms;  // two in one millisecond must not share a file
  Entry e;
  e.name = stampOf(ms) + (live ? kLiveSuffix : "");
  e.file = (fs::path(folder_) / (e.name + kExtension)).string();
  e.live = live;
  e.trainedMs = ms;
  e.trainMs = trainMs;
  e.model = model;
  PendingWrite write{model, software, e.file, {}};
  entries_.push_back(std::move(e));
  // Live mode trains after every stroke: of its models only the newest ones stay on disk.
  int liveCount = 0;
  for (auto it = entries_.rbegin(); it != entries_.rend(); ++it)
    if (it->live && ++liveCount > kLiveModelsKept) write.dropped.push_back(it->file);
  if (!write.dropped.empty())
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& h) {
                                    return std::find(write.dropped.begin(), write.dropped.end(), h.file) != write.dropped.end();
                                  }),
                   entries_.end());
  return write;
}

std::shared_ptr<const PixelModel> ModelHistory::model(int index) {
  entry(index);  // the range check
  Entry& e = entries_[static_cast<size_t>(index)];
  if (!e.model) e.model = std::make_shared<const PixelModel>(readPixelModel(e.file));
  return e.model;
}

bool ModelHistory::keepModel(const std::string& file, std::shared_ptr<const PixelModel> model) {
  const int i = indexOf(file);
  if (i < 0) return false;
  entries_[static_cast<size_t>(i)].model = std::move(model);
  return true;
}

int ModelHistory::indexOf(const std::string& file) const {
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].file == file) return static_cast<int>(i);
  return -1;
}

bool ModelHistory::adopt(const std::string& file, std::shared_ptr<const PixelModel> model, double trainMs) {
  if (folder_.empty() || fs::path(file).parent_path() != fs::path(folder_) || fs::path(file).extension() != kExtension) return false;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  if (keepModel(file, model)) return false;
  Entry e = entryOf(file);
  e.trainMs = trainMs;
  e.model = std::move(model);
  const auto at = std::upper_bound(entries_.begin(), entries_.end(), e.file, [](const std::string& f, const Entry& x) { return f < x.file; });
  entries_.insert(at, std::move(e));
  return true;
}

void ModelHistory::exportTo(int index, const std::string& path) { exportModelWithCard(*model(index), path); }

void exportModelWithCard(const PixelModel& model, const std::string& path) { exportModelWithCard(model, model.provenance, path); }

void exportModelWithCard(const PixelModel& model, const Provenance& provenance, const std::string& path) {
  // Both files are written beside their targets first and renamed into place only when both
  // are on disk: a full disk leaves the previous model and card as they were (it left a new
  // model with the old model's card when the card did not fit).
  const fs::path target(path);
  const std::string card = path + ".md", name = target.filename().string();
  const std::string newModel = (target.parent_path() / ("." + name + ".new")).string(),
                    newCard = (target.parent_path() / ("." + name + ".md.new")).string();
  std::error_code ec;
  const auto write = [&](const char* what, const std::function<void()>& run) {
    try {
      run();
    } catch (const Error& e) {
      fs::remove(newModel, ec);
      fs::remove(newCard, ec);
      std::string why = e.what();
      for (const std::string& tmp : {newModel, newCard})  // the temporary's name
        if (why.rfind(tmp + ": ", 0) == 0) why.erase(0, tmp.size() + 2);
      throw WriteError(path, std::string("cannot export ") + what + " (" + why + "); the model and its card " + card +
                                 " are as they were");
    }
  };
  write("the model", [&] { writePixelModel(model, provenance, newModel); });
  write("its card", [&] { serial::writeFileAtomic(newCard, modelCardMarkdown(model, provenance, name)); });
  fs::rename(newModel, path, ec);
  if (!ec) fs::rename(newCard, card, ec);
  if (ec) {
    fs::remove(newModel, ec);
    fs::remove(newCard, ec);
    throw WriteError(path, "cannot move the exported model into place: " + ec.message());
  }
}

std::string modelSummary(const PixelModel& model) {
  std::ostringstream s;
  s << model.provenance.trainingPixels << " pixels, " << model.classCount() << " classes";
  if (std::isfinite(model.provenance.oobAccuracy)) {
    char oob[32];
    std::snprintf(oob, sizeof oob, "%.1f", 100 * model.provenance.oobAccuracy);
    s << ", out-of-bag " << oob << " %";
  }
  return s.str();
}

}  // namespace tof::forest

#include "core/objects/object_database.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <set>
#include <tbb/parallel_for.h>

#include "core/error/errors.h"

namespace tof::objects {

int ObjectDatabase::kindIndex(DescriptorKind kind) const {
  for (size_t i = 0; i < kinds.size(); ++i)
    if (kinds[i] == kind) return static_cast<int>(i);
  return -1;
}

int ObjectDatabase::instanceCount() const {
  std::set<std::pair<int, std::string>> s;
  for (const auto& e : entries) s.insert({e.classIndex, e.instance});
  return static_cast<int>(s.size());
}

std::vector<int> ObjectDatabase::classCounts() const {
  std::vector<int> n(classes.size(), 0);
  for (const auto& e : entries)
    if (e.classIndex >= 0 && e.classIndex < static_cast<int>(n.size())) ++n[static_cast<size_t>(e.classIndex)];
  return n;
}

cv::Mat ObjectDatabase::featureMatrix() const {
  int cols = 0;
  for (DescriptorKind k : kinds) cols += descriptorLength(k, settings);
  cv::Mat m(static_cast<int>(entries.size()), cols, CV_32F);
  for (size_t r = 0; r < entries.size(); ++r) {
    float* row = m.ptr<float>(static_cast<int>(r));
    for (const auto& part : entries[r].parts) row = std::copy(part.begin(), part.end(), row);
  }
  return m;
}

std::vector<int> ObjectDatabase::labels() const {
  std::vector<int> l;
  l.reserve(entries.size());
  for (const auto& e : entries) l.push_back(e.classIndex);
  return l;
}

std::vector<std::string> ObjectDatabase::columnNames() const { return descriptorColumnNames(kinds, settings); }

ObjectDatabase ObjectDatabase::withKinds(const std::vector<DescriptorKind>& want) const {
  std::vector<int> idx;
  std::string missing;
  for (DescriptorKind k : want) {
    const int i = kindIndex(k);
    if (i < 0) missing += (missing.empty() ? "" : ", ") + descriptorName(k);
    idx.push_back(i);
  }
  if (!missing.empty()) {
    std::string have;
    for (DescriptorKind k : kinds) have += (have.empty() ? "" : ", ") + descriptorName(k);
    throw InvalidArgumentError("the descriptor set asks for " + missing + ", which the database does not hold (it holds " +
                               (have.empty() ? std::string("none") : have) + ")");
  }
  ObjectDatabase out;
  out.classes = classes;
  out.kinds = want;
  out.settings = settings;
  if (std::find(want.begin(), want.end(), DescriptorKind::DenseSift) != want.end()) out.codebook = codebook;
  out.entries.reserve(entries.size());
  for (const auto& e : entries) {
    ObjectEntry n;
    n.classIndex = e.classIndex, n.instance = e.instance, n.view = e.view, n.sequence = e.sequence, n.frame = e.frame;
    for (int i : idx) n.parts.push_back(e.parts[static_cast<size_t>(i)]), n.available.push_back(e.available[static_cast<size_t>(i)]);
    out.entries.push_back(std::move(n));
  }
  return out;
}

ObjectDatabase ObjectDatabase::withEntries(const std::vector<int>& rows) const {
  ObjectDatabase out;
  out.classes = classes, out.kinds = kinds, out.settings = settings, out.codebook = codebook;
  out.entries.reserve(rows.size());
  for (int r : rows) {
    if (r < 0 || r >= static_cast<int>(entries.size())) throw InvalidArgumentError("object database: row " + std::to_string(r) + " out of range");
    out.entries.push_back(entries[static_cast<size_t>(r)]);
  }
  return out;
}

void ObjectDatabase::validate(const std::string& where) const {
  settings.validate();
  std::vector<int> len;
  for (DescriptorKind k : kinds) len.push_back(descriptorLength(k, settings));
  for (size_t r = 0; r < entries.size(); ++r) {
    const auto& e = entries[r];
    const std::string which = "object " + std::to_string(r) + " (" + e.view + ")";
    if (e.classIndex < 0 || e.classIndex >= static_cast<int>(classes.size()))
      throw BadInputError(where, which + " has class index " + std::to_string(e.classIndex) + " of " + std::to_string(classes.size()) + " classes");
    if (e.parts.size() != kinds.size() || e.available.size() != kinds.size())
      throw BadInputError(where, which + " has " + std::to_string(e.parts.size()) + " descriptor parts, the database " +
                                     std::to_string(kinds.size()) + " kinds");
    for (size_t k = 0; k < kinds.size(); ++k) {
      if (static_cast<int>(e.parts[k].size()) != len[k])
        throw BadInputError(where, which + ": its " + descriptorName(kinds[k]) + " has " + std::to_string(e.parts[k].size()) +
                                       " values, the settings give " + std::to_string(len[k]));
      for (float v : e.parts[k])
        if (!std::isfinite(v)) throw BadInputError(where, which + ": its " + descriptorName(kinds[k]) + " holds a value that is not finite");
    }
  }
}

ObjectDatabase describeObjects(const std::vector<LabelledObject>& objects, const std::vector<DescriptorKind>& kinds,
                               const DescriptorSettings& settingsIn, const Codebook* codebook, std::uint64_t seed,
                               const JobControl& job, std::string* note) {
  if (kinds.empty()) throw InvalidArgumentError("describeObjects: no descriptor kinds given");
  settingsIn.validate();
  ObjectDatabase db;
  db.kinds = kinds;
  db.settings = settingsIn;
  std::set<std::string> names;
  for (const auto& o : objects) {
    if (o.className.empty()) throw InvalidArgumentError("describeObjects: object view '" + o.view + "' has no class name");
    names.insert(o.className);
  }
  db.classes.assign(names.begin(), names.end());
  std::string said;
  const bool sift = std::find(kinds.begin(), kinds.end(), DescriptorKind::DenseSift) != kinds.end();
  if (sift) {
    if (codebook && !codebook->empty()) {
      db.codebook = *codebook;
      db.settings.codebookWords = codebook->size();
    } else if (!objects.empty()) {
      std::vector<SegmentedObject> plain;
      std::vector<cv::Mat> descriptors;
      int rows = 0;
      for (const auto& o : objects) {
        job.checkCancelled();
        cv::Mat d = denseSiftDescriptors(o.object, db.settings);
        rows += d.rows;
        if (!d.empty()) descriptors.push_back(d);
      }
      if (rows < 1) {
        said += "dense SIFT: no descriptor on any object (no colour), codebook of 1 zero word; ";
        db.codebook.words = cv::Mat::zeros(1, 128, CV_32F);
        db.codebook.seed = seed;
        db.settings.codebookWords = 1;
      } else {
        if (rows < db.settings.codebookWords) {
          said += "dense SIFT: " + std::to_string(rows) + " descriptors on the training objects, fewer than the " +
                  std::to_string(db.settings.codebookWords) + " words asked: codebook of " + std::to_string(rows) + " words; ";
          db.settings.codebookWords = rows;
        }
        db.codebook = trainCodebook(descriptors, db.settings.codebookWords, seed, job);
        said += "codebook of " + std::to_string(db.codebook.size()) + " words trained on " + std::to_string(db.codebook.trainedOn) +
                " dense SIFT descriptors of " + std::to_string(objects.size()) + " objects; ";
      }
    }
  }
  std::map<std::string, int> classIndex;
  for (size_t i = 0; i < db.classes.size(); ++i) classIndex[db.classes[i]] = static_cast<int>(i);
  db.entries.resize(objects.size());
  std::atomic<long> done{0};
  std::atomic<bool> cancelled{false};
  const long total = static_cast<long>(objects.size());
  tbb::parallel_for(size_t(0), objects.size(), [&](size_t i) {
    if (cancelled.load()) return;
    if (job.cancel && job.cancel->isCancelled()) {
      cancelled = true;
      return;
    }
    const LabelledObject& o = objects[i];
    const ObjectDescription d = describeAll(o.object, kinds, db.settings, db.codebook.empty() ? nullptr : &db.codebook);
    ObjectEntry& e = db.entries[i];
    e.classIndex = classIndex.at(o.className);
    e.instance = o.instance;
    e.view = o.view;
    e.sequence = o.sequence;
    e.frame = o.frame;
    for (const auto& p : d.parts) e.parts.push_back(p.values), e.available.push_back(p.available ? 1 : 0);
    const long n = ++done;
    job.report(n, total, "described " + std::to_string(n) + " of " + std::to_string(total) + " objects");
  });
  job.checkCancelled();
  for (size_t k = 0; k < kinds.size(); ++k) {
    int missing = 0;
    for (const auto& e : db.entries) missing += e.available[k] ? 0 : 1;
    if (missing) said += descriptorName(kinds[k]) + ": no data for " + std::to_string(missing) + " of " + std::to_string(total) + " objects; ";
  }
  if (!said.empty()) said.resize(said.size() - 2);
  if (note) *note = said;
  db.validate("describeObjects");
  return db;
}

}  // namespace tof::objects

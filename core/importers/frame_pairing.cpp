#include "core/importers/frame_pairing.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/error/errors.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/format_registry.h"

namespace fs = std::filesystem;

namespace tof::importers {

std::int64_t secondsToNs(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

namespace {

// Patterns every stream's files must not match when another stream claims them ("*.png" must
// not take "x_depth.png").
std::vector<std::string> claimedPatterns(const StreamPatterns& p) {
  std::vector<std::string> all;
  for (const auto* v : {&p.depth, &p.amplitude, &p.labels, &p.confidence})
    for (const auto& s : *v)
      if (s.find('*') != std::string::npos && s.front() == '*') all.push_back(s);
  all.push_back("*_loc.txt");
  return all;
}

// "*.png": a stream's fallback, which other patterns' files match too.
bool catchAll(const std::string& pattern) { return pattern.size() > 2 && pattern.compare(0, 2, "*.") == 0; }

// The first pattern with files; for streams other than depth, files whose keys meet depth's.
// Another candidate with files the first does not have is a second naming convention in the
// same folder ("000001-depth.png" beside "depth/000002.png"): refused, naming both files,
// rather than importing one convention's frames and silently leaving out the other's.
StreamFiles pickStream(const std::string& folder, const std::vector<std::string>& candidates,
                       const std::vector<std::string>& exclude, const std::map<std::string, std::string>* depthKeys,
                       bool byIndex, const char* role) {
  auto filesOf = [&](const std::string& pattern) {
    auto files = matchFiles(folder, pattern, exclude);
    if (depthKeys && !byIndex) {
      size_t common = 0;
      for (const auto& [k, v] : files) common += depthKeys->count(k);
      if (common == 0) files.clear();
    }
    return files;
  };
  for (size_t i = 0; i < candidates.size(); ++i) {
    auto files = filesOf(candidates[i]);
    if (files.empty()) continue;
    std::set<std::string> chosen;
    for (const auto& [k, v] : files) chosen.insert(v);
    for (size_t j = i + 1; j < candidates.size(); ++j) {
      if (catchAll(candidates[j])) continue;
      for (const auto& [k, other] : filesOf(candidates[j]))
        if (!chosen.count(other)) {
          auto rel = [&](const std::string& f) { return fs::path(f).lexically_relative(folder).string(); };
          throw BadInputError(other, std::string("mixed naming conventions in ") + folder + ": " + role +
                                         " images named both \"" + candidates[i] + "\" (" + rel(files.begin()->second) +
                                         ") and \"" + candidates[j] + "\" (" + rel(other) +
                                         "); keep one convention per folder, or choose one with a file pattern");
        }
    }
    return {candidates[i], std::move(files)};
  }
  return {};
}

// A pattern the user gave: used alone (a name without '*' is one file: a single frame).
std::vector<std::string> userPatterns(const std::string& p) { return {p}; }

FrameLayout findLayout(const std::string& folder, StreamPatterns p, const ImportOptions& opt) {
  if (!opt.depthPattern.empty()) p.depth = userPatterns(opt.depthPattern);
  if (!opt.amplitudePattern.empty()) p.amplitude = userPatterns(opt.amplitudePattern);
  if (!opt.colourPattern.empty()) p.colour = userPatterns(opt.colourPattern);
  if (!opt.labelPattern.empty()) p.labels = userPatterns(opt.labelPattern);
  if (!opt.confidencePattern.empty()) p.confidence = userPatterns(opt.confidencePattern);
  const auto exclude = claimedPatterns(p);
  FrameLayout l;
  l.depth = pickStream(folder, p.depth, {}, nullptr, false, "depth");
  if (l.depth.files.empty()) return l;
  l.amplitude = pickStream(folder, p.amplitude, {l.depth.pattern}, &l.depth.files, opt.matchByIndex, "amplitude");
  l.confidence = pickStream(folder, p.confidence, {l.depth.pattern}, &l.depth.files, opt.matchByIndex, "confidence");
  l.labels = pickStream(folder, p.labels, {l.depth.pattern}, &l.depth.files, opt.matchByIndex, "label");
  std::vector<std::string> notColour = exclude;
  for (const StreamFiles* other : {&l.depth, &l.amplitude, &l.confidence, &l.labels})
    if (!other->pattern.empty()) notColour.push_back(other->pattern);
  l.colour = pickStream(folder, p.colour, notColour, &l.depth.files, opt.matchByIndex, "colour");
  if (!opt.amplitudePattern.empty() && l.amplitude.files.empty())
    throw BadInputError(folder, "no amplitude images match \"" + opt.amplitudePattern + "\"");
  if (!opt.colourPattern.empty() && l.colour.files.empty())
    throw BadInputError(folder, "no colour images match \"" + opt.colourPattern + "\"");
  if (!opt.confidencePattern.empty() && l.confidence.files.empty())
    throw BadInputError(folder, "no confidence images match \"" + opt.confidencePattern + "\"");
  if (!opt.labelPattern.empty() && l.labels.files.empty())
    throw BadInputError(folder, "no label images match \"" + opt.labelPattern + "\"");
  return l;
}

}  // namespace

FrameLayout findFrameLayout(const std::string& source, const std::string& folder, const StreamPatterns& patterns,
                            const ImportOptions& opt) {
  FrameLayout l = findLayout(folder, patterns, opt);
  if (l.depth.files.empty() && opt.depthPattern.empty()) {
    // Frames may sit one folder down (derived_frames/, the sensor tool's output folder).
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.is_directory()) {
        FrameLayout sub = findLayout(entry.path().string(), patterns, opt);
        if (!sub.depth.files.empty()) {
          l = std::move(sub);
          break;
        }
      }
  }
  if (l.depth.files.empty()) {
    const std::string formats = formatIdList();
    throw UnsupportedFormatError(
        source, "no recognisable recording here: no depth images (looked for depth/*.png, "
                "*_depth.png, *-depth.png, depth_*.png, .tiff, .npy, .exr ...; formats: " + formats +
                "; give the depth files as a pattern such as \"*_d.png\")");
  }
  return l;
}

void pairFrames(ImportPlan& plan, const FrameLayout& l, bool byIndex, double fps) {
  const auto keys = sortedKeys(l.depth.files);
  auto byOrder = [](const std::map<std::string, std::string>& files) {
    std::vector<std::string> v;
    for (const auto& k : sortedKeys(files)) v.push_back(files.at(k));
    return v;
  };
  const auto amp = byOrder(l.amplitude.files), col = byOrder(l.colour.files), lab = byOrder(l.labels.files),
             conf = byOrder(l.confidence.files);
  size_t missingColour = 0, missingAmp = 0, missingLabels = 0, missingConf = 0;
  for (size_t i = 0; i < keys.size(); ++i) {
    ImportFrameSource f;
    f.key = keys[i];
    f.depth = l.depth.files.at(keys[i]);
    auto pick = [&](const StreamFiles& s, const std::vector<std::string>& ordered, size_t& missing) -> std::string {
      if (s.files.empty()) return {};
      if (byIndex) {
        if (i < ordered.size()) return ordered[i];
      } else if (auto it = s.files.find(keys[i]); it != s.files.end()) {
        return it->second;
      }
      ++missing;
      return {};
    };
    f.amplitude = pick(l.amplitude, amp, missingAmp);
    f.confidence = pick(l.confidence, conf, missingConf);
    f.colour = pick(l.colour, col, missingColour);
    f.labels = pick(l.labels, lab, missingLabels);
    plan.frames.push_back(std::move(f));
  }
  auto drop = [&](size_t missing, const char* what, std::string ImportFrameSource::*member) {
    if (missing == 0) return;
    plan.note(Text(std::string("%1 depth image(s) have no ") + what + " image and are left out", {Text::verbatim(std::to_string(missing))}));
    plan.frames.erase(std::remove_if(plan.frames.begin(), plan.frames.end(),
                                     [&](const ImportFrameSource& f) { return (f.*member).empty(); }),
                      plan.frames.end());
  };
  drop(missingColour, "colour", &ImportFrameSource::colour);
  drop(missingAmp, "amplitude", &ImportFrameSource::amplitude);
  drop(missingLabels, "label", &ImportFrameSource::labels);
  drop(missingConf, "confidence", &ImportFrameSource::confidence);
  if (byIndex) {
    const size_t n = plan.frames.size();
    for (const auto* s : {&amp, &col, &lab, &conf})
      if (!s->empty() && s->size() != n)
        plan.note(Text("matched by index: %1 files against %2 depth images; the surplus is ignored",
                       {Text::verbatim(std::to_string(s->size())), Text::verbatim(std::to_string(n))}));
  }
  // Timestamps from the names where they hold one, else from the frame rate.
  bool named = !plan.frames.empty();
  for (const auto& f : plan.frames) named = named && timestampFromName(f.key).has_value();
  for (size_t i = 0; i < plan.frames.size(); ++i) {
    auto& f = plan.frames[i];
    f.tofTimestampNs = named ? *timestampFromName(f.key) : secondsToNs(static_cast<double>(i) / fps);
    f.colourTimestampNs = f.tofTimestampNs;
    if (i > 0 && f.tofTimestampNs < plan.frames[i - 1].tofTimestampNs)
      throw BadInputError(f.depth, "its time stamp (from its name) is earlier than that of " + plan.frames[i - 1].depth +
                                       ", which sorts before it: timestamps out of order");
  }
  if (!named && !plan.frames.empty())
    plan.note(Text("the file names hold no timestamps: frames are %1 ms apart (set the frame rate to change it)",
                   {Text::verbatim(std::to_string(1000.0 / fps).substr(0, 5))}));
}

void attachYcbMeta(ImportPlan& plan, const FrameLayout& l) {
  if (l.depth.pattern.rfind("*-depth.", 0) != 0 || plan.frames.empty()) return;
  auto metaOf = [](const ImportFrameSource& f) {
    return (fs::path(f.depth).parent_path() / (f.key + "-meta.mat")).string();
  };
  if (fs::is_regular_file(metaOf(plan.frames.front())))
    for (auto& f : plan.frames) f.meta = metaOf(f);
}

void planLayoutFrames(ImportPlan& plan, const std::string& folder, const StreamPatterns& patterns,
                      const ImportOptions& options) {
  const FrameLayout l = findFrameLayout(plan.source, folder, patterns, options);
  pairFrames(plan, l, options.matchByIndex, options.framesPerSecond);
  attachYcbMeta(plan, l);
}

}  // namespace tof::importers

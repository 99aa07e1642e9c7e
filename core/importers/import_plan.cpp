#include "core/importers/import_plan.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "core/error/errors.h"
#include "core/importers/detail/azure_mkv.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/detail/intrinsics_files.h"
#include "core/importers/detail/mat_v5.h"
#include "core/importers/detail/pcd_frames.h"
#include "core/io/atomic_file.h"
#include "core/io/detail/json_file.h"
#include "core/io/exr_depth.h"
#include "core/io/image_io.h"
#include "core/io/indexed_png.h"
#include "core/io/npy.h"

namespace fs = std::filesystem;

namespace tof {

using importers::matchFiles;
using importers::sortedKeys;

// ---------------------------------------------------------------------------- depth codings

std::string DepthConvention::describe() const {
  switch (coding) {
    case DepthCoding::SunBitRotated: return "SUN RGB-D millimetres, bits rotated by 3";
    case DepthCoding::NyuDisparity: return "NYU raw Kinect disparity, metres = 351.3 / (1092.5 - value)";
    case DepthCoding::Linear: break;
  }
  std::ostringstream s;
  if (std::abs(metresPerUnit - 0.001) < 1e-12)
    s << "millimetres";
  else if (std::abs(metresPerUnit - 0.0002) < 1e-12)
    s << "1/5000 m (TUM)";
  else
    s << metresPerUnit << " m per unit";
  return s.str();
}

cv::Mat decodeDepth(const cv::Mat& raw, const DepthConvention& c) {
  if (raw.type() != CV_16UC1)
    throw InvalidArgumentError("a depth image to decode must be 16-bit, 1 channel, not " + describeImageType(raw.type()));
  bool swap = false;
  if (c.coding == DepthCoding::NyuDisparity) {
    // Kinect disparity is 11-bit. NYU's raw dumps store the PGM little-endian against the PGM
    // specification, so a big-endian reader (OpenCV) sees swapped bytes: values above 2047.
    const int above = cv::countNonZero(raw > 2047);
    swap = static_cast<size_t>(above) > raw.total() / 100;
  }
  cv::Mat out(raw.size(), CV_32FC1);
  for (int y = 0; y < raw.rows; ++y) {
    const auto* in = raw.ptr<std::uint16_t>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x) {
      std::uint16_t v = in[x];
      float m = NAN;
      switch (c.coding) {
        case DepthCoding::Linear:
          if (v) m = static_cast<float>(v * c.metresPerUnit);
          break;
        case DepthCoding::SunBitRotated: {
          const std::uint16_t mm = static_cast<std::uint16_t>((v >> 3) | (v << 13));
          if (mm) m = mm * 0.001f;
          break;
        }
        case DepthCoding::NyuDisparity:
          if (swap) v = static_cast<std::uint16_t>((v >> 8) | (v << 8));
          if (v > 0 && v < 2047) m = static_cast<float>(351.3 / (1092.5 - v));
          if (!(m > 0)) m = NAN;
          break;
      }
      o[x] = m;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------- formats

const std::vector<ImportFormatInfo>& importFormats() {
  static const std::vector<ImportFormatInfo> formats = {
      {"tum", "TUM RGB-D sequence: rgb.txt and depth.txt, depth PNG in 1/5000 m, pairs by nearest timestamp"},
      {"images",
       "image-sequence folders: 16-bit depth PNG/TIFF (mm unless a depth scale is given), float depth TIFF, OpenEXR "
       "or .npy (metres), optional amplitude/IR, colour PNG/JPEG and label images or arrays, matched by name "
       "pattern or index (Redwood rgbd.match, YCB-Video -depth/-color/-label/-meta.mat too)"},
      {"azure-kinect", "Azure Kinect frames (depth_*.png, ir_*.png, color_*.jpg) with the device's calibration.json"},
      {"azure-mkv",
       "Azure Kinect recording (.mkv from k4arecorder): depth, IR and colour tracks, the factory calibration inside"},
      {"pcd", "organized PCD clouds (XYZ, XYZRGB(A), XYZI) through PCL: depth image and intrinsics from the cloud"},
      {"nyu", "NYU Depth v2 raw frames: Kinect disparity PGM and colour PPM, NYU toolbox calibration"},
      {"sun", "SUN RGB-D frames: bit-rotated millimetre depth PNG, colour JPEG, intrinsics.txt"},
      {"washington", "University of Washington RGB-D Object / Scenes: *_depth.png, *.png, optional *_mask.png"},
      {"cleargrasp", "ClearGrasp real frames: *-transparent-depth-img.exr (metres), *-transparent-rgb-img.jpg, *-mask.png, "
                     "camera_intrinsics.yaml"},
  };
  return formats;
}

namespace {

constexpr double kNsPerS = 1e9;
constexpr float kFarInvalidM = 65504.0f;

std::int64_t secondsToNs(double s) { return static_cast<std::int64_t>(std::llround(s * kNsPerS)); }

bool hasFiles(const std::string& folder, const std::string& pattern) { return !matchFiles(folder, pattern).empty(); }

bool fileContains(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > (8u << 20)) return false;
  return readFileBytes(path).find(text) != std::string::npos;
}

// UW RGB-D Scenes v1: a folder NAME holding NAME_K.png and NAME_K_depth.png (K = 1, 2, ...), its
// labelled boxes in NAME.mat beside it. Its frames carry no masks, so the object dataset's rule
// above does not see it; without this it imports as plain images with the generic fx = 525.
bool isUwScenesFolder(const std::string& source) {
  fs::path dir = fs::absolute(source).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "table_1/"
  const std::string name = dir.filename().string();
  if (name.empty()) return false;
  const auto depth = matchFiles(source, "*_depth.png");
  if (depth.empty()) return false;
  std::error_code ec;
  if (fs::is_regular_file(dir.parent_path() / (name + ".mat"), ec)) return true;
  // Without the .mat: every depth file is NAME_<digits>_depth.png beside its NAME_<digits>.png.
  for (const auto& [key, path] : depth) {
    const std::string file = fs::path(path).filename().string();
    const std::string stem = file.substr(0, file.size() - 10);  // less "_depth.png"
    if (stem.size() <= name.size() + 1 || stem.compare(0, name.size() + 1, name + "_") != 0) return false;
    if (!std::all_of(stem.begin() + static_cast<long>(name.size()) + 1, stem.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      return false;
    if (!fs::is_regular_file(fs::path(path).parent_path() / (stem + ".png"), ec)) return false;
  }
  return true;
}

std::string detectFormat(const std::string& source) {
  if (fs::is_regular_file(source)) {
    if (fs::path(source).extension() == ".pcd") return "pcd";
    if (fs::path(source).extension() == ".mkv") return "azure-mkv";
    throw UnsupportedFormatError(source, "a single file can only be imported if it is a PCD cloud or an Azure Kinect .mkv "
                                         "recording; give the folder that holds the recording's images");
  }
  if (hasFiles(source, "*.pcd")) return "pcd";
  if (fs::exists(fs::path(source) / "rgb.txt") && fs::exists(fs::path(source) / "depth.txt")) return "tum";
  for (const fs::path& c : {fs::path(source) / "calibration.json", fs::path(source).parent_path() / "calibration.json"})
    if (fileContains(c.string(), "CalibrationInformation")) return "azure-kinect";
  if (hasFiles(source, "*.pgm") && hasFiles(source, "*.ppm")) return "nyu";
  if (fs::exists(fs::path(source) / "intrinsics.txt") && fs::is_directory(fs::path(source) / "depth") &&
      fs::is_directory(fs::path(source) / "image"))
    return "sun";
  if (hasFiles(source, "*_depth.png") && (hasFiles(source, "*_mask.png") || hasFiles(source, "*_loc.txt")))
    return "washington";
  if (isUwScenesFolder(source)) return "washington";
  if (hasFiles(source, "*-transparent-depth-img.exr")) return "cleargrasp";
  std::error_code ec;  // ClearGrasp's own layout keeps the frames one folder down (d435/)
  for (const auto& sub : fs::directory_iterator(source, ec))
    if (sub.is_directory() && hasFiles(sub.path().string(), "*-transparent-depth-img.exr")) return "cleargrasp";
  return "images";
}

// One stream's candidate file patterns, most specific first.
struct StreamPatterns {
  std::vector<std::string> depth, amplitude, colour, labels;
  std::vector<std::string> confidence = {"confidence/*.png", "conf/*.png", "*_confidence.png", "*_conf.png", "confidence_*.png"};
};

StreamPatterns defaultPatterns(const std::string& format) {
  if (format == "azure-kinect") return {{"depth_*.png"}, {"ir_*.png"}, {"color_*.jpg", "color_*.png"}, {}};
  if (format == "nyu") return {{"*_depth.pgm", "d-*.pgm", "*.pgm"}, {}, {"*_color.ppm", "r-*.ppm", "*.ppm"}, {}};
  if (format == "sun") return {{"depth/*.png"}, {}, {"image/*.jpg", "image/*.png"}, {}};
  if (format == "washington") return {{"*_depth.png"}, {}, {"*.png"}, {"*_mask.png"}};
  // The raw D435 depth beside its colour; the opaque replicas' depth is the dataset's truth.
  if (format == "cleargrasp") return {{"*-transparent-depth-img.exr"}, {}, {"*-transparent-rgb-img.jpg"}, {"*-mask.png"}};
  return {{"depth/*.png", "depth/*.tiff", "depth/*.tif", "depth/*.npy", "depth/*.exr", "*_depth.png", "*_depth.tiff",
           "*_depth.tif", "*_depth.npy", "*_depth.exr", "*-depth.png", "*-depth.npy", "*-depth.exr", "depth_*.png",
           "depth_*.npy", "depth_*.exr", "depth*.png"},
          {"amplitude/*.png", "amplitude/*.npy", "ir/*.png", "ir/*.npy", "*_amplitude.png", "*_amplitude.npy",
           "*_ir.png", "*_ir.npy", "ir_*.png", "ir_*.npy"},
          {"colour/*.png", "colour/*.jpg", "color/*.png", "color/*.jpg", "rgb/*.png", "rgb/*.jpg", "image/*.png",
           "image/*.jpg", "*_rgb.png", "*_rgb.tiff", "*_rgb.tif", "*_colour.png", "*_color.png", "*_color.jpg",
           "*-color.png", "*-color.jpg", "color_*.jpg", "color_*.png", "*.png", "*.jpg"},
          {"labels/*.png", "labels/*.npy", "*_labels.png", "*_labels.npy", "*_label.png", "*_label.npy", "*-label.png",
           "*-label.npy", "*_mask.png", "*_mask.npy", "segmask_*.png"}};
}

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

struct StreamFiles {
  std::string pattern;
  std::map<std::string, std::string> files;  // key -> path
};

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

// ------------------------------------------------------------------- labels and class files

std::map<int, std::string> readClassFile(const std::string& path) {
  std::map<int, std::string> out;
  const std::string text = readFileBytes(path);
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    const nlohmann::json j = detail::readJsonFile(path);
    for (auto it = j.begin(); it != j.end(); ++it) {
      int value = 0;
      try {
        size_t used = 0;
        value = std::stoi(it.key(), &used);
        if (used != it.key().size()) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw BadInputError(path, "key \"" + it.key() + "\" is not a label value (expected {\"255\": \"apple\", ...})");
      }
      if (!it.value().is_string()) throw BadInputError(path, "the name of label value " + it.key() + " is not a string");
      out[value] = it.value().get<std::string>();
    }
  } else {
    std::istringstream s(text);
    std::string line;
    int number = 0;
    while (std::getline(s, line)) {
      ++number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const size_t a = line.find_first_not_of(" \t");
      if (a == std::string::npos || line[a] == '#') continue;
      std::istringstream ls(line);
      int value;
      std::string name;
      if (!(ls >> value)) throw BadInputError(path + ":" + std::to_string(number), "expected \"value name\"");
      std::getline(ls, name);
      name.erase(0, name.find_first_not_of(" \t"));
      out[value] = name;
    }
  }
  for (const auto& [v, n] : out)
    if (v < 0 || v > 65535) throw BadInputError(path, "label value " + std::to_string(v) + " is outside 0..65535");
  if (out.empty()) throw BadInputError(path, "the class file names no classes");
  return out;
}

bool meansUnlabelled(const std::string& name) {
  std::string l = name;
  std::transform(l.begin(), l.end(), l.begin(), ::tolower);
  return l.empty() || l == "unlabelled" || l == "unlabeled" || l == "void" || l == "ignore";
}

std::string extensionOf(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// What numpy calls readNpyImage()'s matrices, for messages.
std::string npyTypeName(int type) {
  switch (CV_MAT_DEPTH(type)) {
    case CV_8U: return "uint8 (or bool)";
    case CV_16U: return "uint16";
    case CV_16S: return "int16";
    case CV_32S: return "int32 (or int64)";
    case CV_32F: return "float32";
    case CV_64F: return "float64";
    default: return describeImageType(type);
  }
}

cv::Mat readLabelImage(const std::string& path, std::vector<Rgb>* palette) {
  if (extensionOf(path) == ".npy") {
    // Class indices as an integer array; any integer type whose values fit 0..65535.
    cv::Mat m = readNpyImage(path);
    if (m.depth() == CV_32F || m.depth() == CV_64F)
      throw BadInputError(path, "label array is " + npyTypeName(m.type()) + "; expected integer class indices");
    if (m.depth() == CV_16S || m.depth() == CV_32S) {
      double lo = 0, hi = 0;
      cv::Point at;
      cv::minMaxLoc(m, &lo, &hi, &at);
      if (lo < 0)
        throw BadInputError(path, "label array holds " + std::to_string(static_cast<long>(lo)) + " at pixel (" +
                                      std::to_string(at.x) + ", " + std::to_string(at.y) +
                                      "); class indices are 0..65535");
      cv::minMaxLoc(m, &lo, &hi, nullptr, &at);
      if (hi > 65535)
        throw BadInputError(path, "label array holds " + std::to_string(static_cast<long>(hi)) + " at pixel (" +
                                      std::to_string(at.x) + ", " + std::to_string(at.y) +
                                      "); class indices are 0..65535");
      m.convertTo(m, CV_16U);
    }
    return m;
  }
  // A palette PNG keeps its indices (OpenCV would expand it to colour); anything else as stored.
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  if (in && std::string(sig + 1, 3) == "PNG") {
    try {
      IndexedImage im = readIndexedPng(path);
      if (palette) *palette = im.palette;
      return im.indices;
    } catch (const BadInputError&) {
      // not 8-bit palette/grey: a 16-bit PNG, read below
    }
  }
  cv::Mat m = readImageChecked(path, {0, 0, -1, "label"});
  if (m.type() != CV_8UC1 && m.type() != CV_16UC1)
    throw BadInputError(path, "label image is " + describeImageType(m.type()) +
                                  "; expected class indices (palette PNG or 8/16-bit greyscale)");
  return m;
}

// Builds the class table and value -> id map of a plan's label images.
void planLabels(ImportPlan& plan, const ImportOptions& opt, const std::string& defaultObjectName) {
  std::map<int, std::string> names;
  std::vector<Rgb> palette;
  if (!opt.classFile.empty()) {
    names = readClassFile(opt.classFile);
  } else {
    // No class file: the values found in the label images are the classes.
    std::set<int> values;
    for (const auto& f : plan.frames) {
      std::vector<Rgb> pal;
      const cv::Mat m = readLabelImage(f.labels, &pal);
      if (palette.empty()) palette = pal;
      cv::Mat m16;
      m.convertTo(m16, CV_16U);
      for (int y = 0; y < m16.rows; ++y)
        for (int x = 0; x < m16.cols; ++x) values.insert(m16.at<std::uint16_t>(y, x));
      if (values.size() > 1000)
        throw BadInputError(f.labels, "more than 1000 different label values: not a label image (or give a class file)");
    }
    // A two-valued image (0 and 1 or 255) without a palette is a foreground mask.
    const bool mask = values.size() == 2 && *values.begin() == 0 && (*values.rbegin() == 255 || *values.rbegin() == 1) &&
                      palette.empty();
    for (int v : values) {
      if (mask)
        names[v] = v == 0 ? "background" : (defaultObjectName.empty() ? "object" : defaultObjectName);
      else
        names[v] = v == 0 ? "unlabelled" : "class " + std::to_string(v);
    }
    if (mask)
      plan.notes.push_back("label images are masks: 0 is \"background\", " + std::to_string(*values.rbegin()) + " \"" +
                           names.rbegin()->second + "\" (give a class file to name them otherwise)");
  }
  std::uint16_t next = 1;
  for (const auto& [value, name] : names) {
    if (meansUnlabelled(name)) {
      plan.labelClass[value] = kUnlabelled;
      continue;
    }
    const Rgb colour = static_cast<size_t>(value) < palette.size() ? palette[static_cast<size_t>(value)]
                                                                   : distinctClassColour(next - 1u);
    if (auto existing = plan.info.classes.idOf(name)) {
      plan.labelClass[value] = *existing;  // two values, one class
      continue;
    }
    plan.info.classes.add(ClassInfo{next, name, colour});
    plan.labelClass[value] = next++;
  }
  plan.info.hasGroundTruth = true;
}

// ------------------------------------------------------------------------ frame pairing

struct Layout {
  StreamFiles depth, amplitude, confidence, colour, labels;
};

void pairFrames(ImportPlan& plan, const Layout& l, bool byIndex, double fps) {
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
    plan.notes.push_back(std::to_string(missing) + " depth image(s) have no " + what + " image and are left out");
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
        plan.notes.push_back("matched by index: " + std::to_string(s->size()) + " files against " + std::to_string(n) +
                             " depth images; the surplus is ignored");
  }
  // Timestamps from the names where they hold one, else from the frame rate.
  bool named = !plan.frames.empty();
  for (const auto& f : plan.frames) named = named && importers::timestampFromName(f.key).has_value();
  for (size_t i = 0; i < plan.frames.size(); ++i) {
    auto& f = plan.frames[i];
    f.tofTimestampNs = named ? *importers::timestampFromName(f.key) : secondsToNs(static_cast<double>(i) / fps);
    f.colourTimestampNs = f.tofTimestampNs;
    if (i > 0 && f.tofTimestampNs < plan.frames[i - 1].tofTimestampNs)
      throw BadInputError(f.depth, "its time stamp (from its name) is earlier than that of " + plan.frames[i - 1].depth +
                                       ", which sorts before it: timestamps out of order");
  }
  if (!named && !plan.frames.empty())
    plan.notes.push_back("the file names hold no timestamps: frames are " + std::to_string(1000.0 / fps).substr(0, 5) +
                         " ms apart (set the frame rate to change it)");
}

Layout findLayout(const std::string& folder, const std::string& format, const ImportOptions& opt) {
  StreamPatterns p = defaultPatterns(format);
  if (!opt.depthPattern.empty()) p.depth = userPatterns(opt.depthPattern);
  if (!opt.amplitudePattern.empty()) p.amplitude = userPatterns(opt.amplitudePattern);
  if (!opt.colourPattern.empty()) p.colour = userPatterns(opt.colourPattern);
  if (!opt.labelPattern.empty()) p.labels = userPatterns(opt.labelPattern);
  if (!opt.confidencePattern.empty()) p.confidence = userPatterns(opt.confidencePattern);
  const auto exclude = claimedPatterns(p);
  Layout l;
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

// Redwood / Open3D: rgbd.match lists "depth/00000.png color/00000.jpg" pairs.
bool planFromMatchFile(ImportPlan& plan, const std::string& folder, double fps) {
  const fs::path match = fs::path(folder) / "rgbd.match";
  if (!fs::exists(match)) return false;
  std::ifstream in(match);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream s(line);
    ImportFrameSource f;
    std::string d, c;
    if (!(s >> d >> c))
      throw BadInputError(match.string() + ":" + std::to_string(number), "expected \"depth-file colour-file\"");
    f.depth = (fs::path(folder) / d).string();
    f.colour = (fs::path(folder) / c).string();
    f.key = fs::path(d).stem().string();
    f.tofTimestampNs = f.colourTimestampNs = secondsToNs(static_cast<double>(plan.frames.size()) / fps);
    plan.frames.push_back(std::move(f));
  }
  plan.notes.push_back("frames paired by rgbd.match; " + std::to_string(1000.0 / fps).substr(0, 5) + " ms apart (set the frame rate to change it)");
  return true;
}

void planTum(ImportPlan& plan, const std::string& folder, const ImportOptions& opt) {
  const std::string rgbList = (fs::path(folder) / "rgb.txt").string(), depthList = (fs::path(folder) / "depth.txt").string();
  const auto rgb = importers::readTimedList(rgbList), depth = importers::readTimedList(depthList);
  if (depth.empty()) throw BadInputError(depthList, "lists no depth images");
  const auto pairs = importers::associateByTime(depth, rgb, opt.maxTimeGapS);
  for (const auto& [d, c] : pairs) {
    ImportFrameSource f;
    f.key = std::to_string(depth[d].seconds);
    f.depth = (fs::path(folder) / depth[d].path).string();
    f.colour = (fs::path(folder) / rgb[c].path).string();
    f.tofTimestampNs = secondsToNs(depth[d].seconds);
    f.colourTimestampNs = secondsToNs(rgb[c].seconds);
    plan.frames.push_back(std::move(f));
  }
  const size_t unmatchedDepth = depth.size() - pairs.size(), unmatchedRgb = rgb.size() - pairs.size();
  if (unmatchedDepth || unmatchedRgb) {
    std::ostringstream s;
    s << unmatchedDepth << " of " << depth.size() << " depth and " << unmatchedRgb << " of " << rgb.size()
      << " colour images have no partner within " << opt.maxTimeGapS * 1000 << " ms and are left out";
    plan.notes.push_back(s.str());
  }
}

void planNyuTimes(ImportPlan& plan, const Layout& l, const ImportOptions& opt) {
  // Raw NYU dumps: d-<time>-<n>.pgm, r-<time>-<n>.ppm, paired by nearest time as the toolbox does.
  auto timed = [](const std::map<std::string, std::string>& files) {
    std::vector<importers::TimedFile> v;
    for (const auto& [k, p] : files) {
      importers::TimedFile t;
      try {
        t.seconds = std::stod(k.substr(0, k.find('-')));
      } catch (const std::exception&) {
        throw BadInputError(p, "NYU raw frame name holds no time stamp");
      }
      t.path = p;
      v.push_back(t);
    }
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.seconds < b.seconds; });
    return v;
  };
  const auto d = timed(l.depth.files), c = timed(l.colour.files);
  const auto pairs = importers::associateByTime(d, c, std::max(opt.maxTimeGapS, 0.05));
  for (const auto& [i, j] : pairs) {
    ImportFrameSource f;
    f.key = fs::path(d[i].path).stem().string();
    f.depth = d[i].path;
    f.colour = c[j].path;
    f.tofTimestampNs = secondsToNs(d[i].seconds);
    f.colourTimestampNs = secondsToNs(c[j].seconds);
    plan.frames.push_back(std::move(f));
  }
  if (pairs.size() < d.size())
    plan.notes.push_back(std::to_string(d.size() - pairs.size()) + " depth frames have no colour frame close in time");
}

// --------------------------------------------------------------------------- intrinsics

// An image's size from its header (PNG, TIFF, JPEG, BMP, PNM, .npy, OpenEXR), no pixels decoded.
cv::Size frameImageSize(const std::string& path, const std::string& role) {
  const std::string ext = extensionOf(path);
  if (ext == ".npy") return readNpyImageSize(path);
  if (ext == ".exr") return readExrSize(path);
  return readImageSize(path, role);
}

std::string sizeText(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// Every frame's images against the first frame's sizes, from their headers: mixed resolutions
// are refused before anything is converted (0.02 ms a file; docs/recordings.md).
void checkFrameSizes(const ImportPlan& plan, cv::Size depth, cv::Size colour) {
  const ImportFrameSource& first = plan.frames.front();
  auto check = [&](const ImportFrameSource& f, const std::string& file, const char* role, cv::Size expected,
                   const std::string& firstFile) {
    if (file.empty()) return;
    const cv::Size size = frameImageSize(file, role);
    if (size != expected)
      throw BadInputError(file, "frame " + f.key + "'s " + role + " image is " + sizeText(size) + ", the first frame's (" +
                                    firstFile + ") " + sizeText(expected) +
                                    ": mismatched image sizes within one recording (import each resolution separately)");
  };
  for (const ImportFrameSource& f : plan.frames) {
    check(f, f.depth, "depth", depth, first.depth);
    check(f, f.amplitude, "amplitude", depth, first.depth);
    check(f, f.confidence, "confidence", depth, first.depth);
    check(f, f.labels, "label", depth, first.depth);
    if (colour.width > 0) check(f, f.colour, "colour", colour, first.colour);
  }
}

cv::Mat readColour(const std::string& path) {
  cv::Mat m = readImageChecked(path, {0, 0, -1, "colour"});
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) throw BadInputError(path, "colour image is " + describeImageType(m.type()) + "; expected 8 bits");
  if (m.channels() == 1) cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  return m;
}

// A depth image as stored: CV_16UC1 (units of the depth convention) or CV_32FC1 (metres). `how`
// (if given) says what was read, for the plan's notes.
cv::Mat readRawDepth(const std::string& path, std::string* how = nullptr) {
  const std::string ext = extensionOf(path);
  if (ext == ".npy") {
    cv::Mat m = readNpyImage(path);
    if (how)
      *how = "depth arrays (.npy) are " + npyTypeName(m.type()) + (m.depth() == CV_16U ? "" : ": read as metres");
    if (m.depth() == CV_64F) m.convertTo(m, CV_32F);
    if (m.type() != CV_16UC1 && m.type() != CV_32FC1)
      throw BadInputError(
          path, "depth array is " + npyTypeName(m.type()) +
                    "; expected float32 or float64 metres, or uint16 (millimetres unless a depth scale is given)");
    return m;
  }
  if (ext == ".exr") {
    ExrDepth d = readExrDepth(path);
    if (how) *how = "depth images are OpenEXR, channel " + d.channel + ": read as metres";
    return d.depth;
  }
  const cv::Mat m = readImageChecked(path, {0, 0, -1, "depth"});
  if (m.type() != CV_16UC1 && m.type() != CV_32FC1)
    throw BadInputError(path, "depth image is " + describeImageType(m.type()) +
                                  "; expected 16-bit unsigned (PNG/TIFF/PGM) or 32-bit float (TIFF, metres)");
  return m;
}

// 16-bit depth whose values never exceed 255 over the first frames: depths of at most 0.255 m
// (in millimetres) from a Kinect or RealSense mean 8-bit depth saved as 16-bit (or a depth
// scale lost). A note the user sees before importing, not a refusal: near-range ToF cameras
// (pmd pico flexx from 0.1 m) and depth in centimetres can hold such values legitimately.
void warnIfEightBitDepth(ImportPlan& plan, const cv::Mat& firstRaw) {
  constexpr int kFrames = 3;
  double largest = 0;
  cv::minMaxLoc(firstRaw, nullptr, &largest);
  const size_t n = std::min<size_t>(kFrames, plan.frames.size());
  for (size_t i = 1; i < n && largest <= 255; ++i) {
    const cv::Mat raw = readRawDepth(plan.frames[i].depth);
    if (raw.type() != CV_16UC1) return;
    double hi = 0;
    cv::minMaxLoc(raw, nullptr, &hi);
    largest = std::max(largest, hi);
  }
  if (largest > 255 || largest * plan.depth.metresPerUnit > 0.2555) return;
  std::ostringstream s;
  s.precision(3);
  s << "warning: " << plan.frames.front().depth << ": no value of the 16-bit depth images exceeds 255 over the first "
    << n << " frame" << (n == 1 ? "" : "s") << " (the largest is " << static_cast<int>(largest) << ", "
    << largest * plan.depth.metresPerUnit << " m as " << plan.depth.describe()
    << "): 8-bit depth saved as 16-bit? Check the source, or give its depth scale (--depth-scale)";
  plan.notes.push_back(s.str());
}

CameraModel defaultCamera(int w, int h, ImportPlan& plan) {
  // PrimeSense / Kinect v1 defaults at 640x480 (Open3D's camera_primesense.json), scaled.
  const double s = w / 640.0;
  plan.intrinsicsSource = "assumed: PrimeSense defaults (fx = fy = 525 px at 640x480, centred); the source has "
                          "no intrinsics (give the sensor's intrinsics)";
  plan.notes.push_back("no intrinsics in the source: assuming PrimeSense defaults; give your sensor's intrinsics");
  return CameraModel("tof", w, h, {525.0 * s, 525.0 * s, (w - 1) / 2.0, (h - 1) / 2.0});
}

// `image`: the first frame's image of that camera, named in the message.
CameraModel sized(const CameraModel& c, int w, int h, const std::string& file, const std::string& image) {
  if (c.width() == w && c.height() == h) return c;
  if (c.width() != 0 && (c.width() != w || c.height() != h))
    throw BadInputError(file, "the intrinsics are for " + std::to_string(c.width()) + "x" + std::to_string(c.height()) +
                                  " images, the depth images are " + std::to_string(w) + "x" + std::to_string(h) + " (" +
                                  image + "): intrinsics of another camera or mode (give the sensor's intrinsics for " +
                                  "this resolution)");
  return CameraModel(c.name(), w, h, c.intrinsics(), c.distortion());
}

// YCB-Video's <key>-meta.mat: depth = value / factor_depth metres, and the camera matrix.
struct YcbMeta {
  double factorDepth = 0;
  Intrinsics k;
};

YcbMeta readYcbMeta(const std::string& path) {
  const auto arrays = importers::readMatArrays(path, {"factor_depth", "intrinsic_matrix"});
  const auto factor = arrays.find("factor_depth"), k = arrays.find("intrinsic_matrix");
  if (factor == arrays.end()) throw BadInputError(path, "has no factor_depth (YCB-Video's depth scale)");
  if (k == arrays.end()) throw BadInputError(path, "has no intrinsic_matrix (YCB-Video's camera matrix)");
  if (factor->second.values.size() != 1 || !(factor->second.values[0] > 0) || !std::isfinite(factor->second.values[0]))
    throw BadInputError(path, "factor_depth must be one positive number");
  const importers::MatArray& K = k->second;
  if (K.dims.size() != 2 || K.rows() != 3 || K.cols() != 3) throw BadInputError(path, "intrinsic_matrix must be 3x3");
  if (K.at(1, 0) != 0 || K.at(2, 0) != 0 || K.at(2, 1) != 0 || K.at(2, 2) != 1 || !(K.at(0, 0) > 0) ||
      !(K.at(1, 1) > 0))
    throw BadInputError(path, "intrinsic_matrix is not a camera matrix [fx 0 cx; 0 fy cy; 0 0 1]");
  if (K.at(0, 1) != 0) throw BadInputError(path, "intrinsic_matrix has a skew, which the pinhole camera here has not");
  return {factor->second.values[0], {K.at(0, 0), K.at(1, 1), K.at(0, 2), K.at(1, 2)}};
}

// autolab perception's <camera>.intr (Dex-Net's PhoXi and Kinect v2 folders) beside the frames:
// the only one, or the only one made for the depth images' size. Files of that name that are not
// autolab's JSON are not intrinsics for us and are passed over.
std::string intrFileFor(const std::string& folder, int w, int h) {
  std::vector<std::pair<std::string, nlohmann::json>> intr;
  for (const auto& [k, path] : matchFiles(folder, "*.intr")) {
    try {
      nlohmann::json j = detail::readJsonFile(path);
      if (j.is_object() && j.contains("_fx")) intr.emplace_back(path, std::move(j));
    } catch (const BadInputError&) {
    }
  }
  if (intr.size() == 1) return intr.front().first;
  std::string found;
  for (const auto& [path, j] : intr) {
    const auto size = [&](const char* key) {
      return j.contains(key) && j[key].is_number_integer() ? j[key].get<int>() : 0;
    };
    if (size("_width") == w && size("_height") == h) {
      if (!found.empty()) return {};  // two for this size: the user says which
      found = path;
    }
  }
  return found;
}

// Format knowledge that is not in the files: published calibrations.
void formatCameras(ImportPlan& plan, int w, int h, int cw, int ch, std::optional<CameraModel>& depth,
                   std::optional<ColourCamera>& colour) {
  if (plan.format == "nyu" && w == 640 && h == 480) {
    // NYU Depth v2 toolbox, camera_params.m (Silberman et al.): depth and colour cameras.
    Distortion dd, dc;
    dd.coeffs = {-9.9897236553084481e-02, 3.9065324602765344e-01, 1.9290592870229277e-03, -1.9422022475975055e-03,
                 -5.1031725053400578e-01, 0, 0, 0};
    dc.coeffs = {2.0796615318809061e-01, -5.8613825163911781e-01, 7.2231363135888329e-04, 1.0479627195765181e-03,
                 4.9856986684705107e-01, 0, 0, 0};
    depth = CameraModel("tof", w, h, {5.8262448167737955e+02, 5.8269103270988637e+02, 3.1304475870804731e+02,
                                      2.3844389626620386e+02}, dd);
    ColourCamera c;
    c.camera = CameraModel("colour", cw, ch, {5.1885790117450188e+02, 5.1946961112127485e+02, 3.2558244941119034e+02,
                                              2.5373616633400465e+02}, dc);
    // The toolbox's rotation R and translation t (metres) map colour-camera points into the
    // depth camera for its own axis conventions; as x_colour = T x_depth ours is their inverse.
    // Checked on the NYU sample frame: depth edges land on colour edges (tests/core/importers).
    Eigen::Matrix3d R;
    R << 9.9997798940829263e-01, 5.0518419386157446e-03, 4.3011152014118693e-03, -5.0359919480810989e-03,
        9.9998051861143999e-01, -3.6879781309514218e-03, -4.3196624923060242e-03, 3.6662365748484798e-03,
        9.9998394948385538e-01;
    Eigen::Isometry3d depthFromColour = Eigen::Isometry3d::Identity();
    depthFromColour.linear() = R;
    depthFromColour.translation() = Eigen::Vector3d(2.5031875059141302e-02, 6.6238747008330102e-04, -2.9342312935846411e-04);
    c.colourFromTof = depthFromColour.inverse();
    colour = c;
    plan.intrinsicsSource = "NYU Depth v2 toolbox calibration (camera_params.m)";
    plan.colourRegisteredToDepth = false;
  } else if (plan.format == "washington") {
    // The dataset's own depthtoclouds.m: f = 570.3 px, centre (320, 240) 1-based.
    const double s = w / 640.0;
    depth = CameraModel("tof", w, h, {570.3 * s, 570.3 * s, 319.0 * s, 239.0 * s});
    plan.intrinsicsSource = "University of Washington RGB-D dataset (depthtoclouds.m: f = 570.3 px, centre 319, 239)";
  } else if (plan.format == "tum" && w == 640 && h == 480) {
    depth = CameraModel("tof", w, h, {525.0, 525.0, 319.5, 239.5});
    plan.intrinsicsSource = "TUM RGB-D default for registered depth (fx = fy = 525, cx = 319.5, cy = 239.5; "
                            "give an intrinsics file for the fr1/fr2/fr3 calibrations)";
  }
}

void planCameras(ImportPlan& plan, const ImportOptions& opt, const std::string& folder, int w, int h, int cw, int ch,
                 std::optional<double>& fileScale) {
  std::optional<CameraModel> depth;
  std::optional<ColourCamera> colour;
  // 1. what the format's own files say
  std::string file = opt.intrinsicsFile;
  const std::string meta = plan.frames.empty() ? std::string() : plan.frames.front().meta;
  if (file.empty() && meta.empty()) {
    std::vector<fs::path> candidates = {
        fs::path(folder) / "calibration.json", fs::path(folder).parent_path() / "calibration.json",
        fs::path(folder) / "intrinsics.txt", fs::path(folder) / "camera_intrinsics.json",
        fs::path(folder) / "intrinsics.json", fs::path(folder) / "camera_intrinsics.yaml"};
    // Frames found one folder down (ClearGrasp's d435/) keep their camera file beside them.
    const fs::path frameDir = plan.frames.empty() ? fs::path(folder) : fs::path(plan.frames.front().depth).parent_path();
    if (frameDir.lexically_normal() != fs::path(folder).lexically_normal())
      for (const char* name : {"camera_intrinsics.yaml", "camera_intrinsics.json", "intrinsics.json", "intrinsics.txt"})
        candidates.push_back(frameDir / name);
    for (const auto& c : candidates)
      // A calibration.json counts if it is a sensor's or ours, not any JSON of that name.
      if (fs::is_regular_file(c) && (c.filename() != "calibration.json" || fileContains(c.string(), "CalibrationInformation") ||
                                     fileContains(c.string(), "tofworkbench.rig"))) {
        file = c.string();
        break;
      }
    if (file.empty()) file = intrFileFor(folder, w, h);
  }
  formatCameras(plan, w, h, cw, ch, depth, colour);
  if (!meta.empty()) {
    const YcbMeta m = readYcbMeta(meta);
    fileScale = 1.0 / m.factorDepth;
    depth = CameraModel("tof", w, h, m.k);
    plan.intrinsicsSource = "YCB-Video intrinsic_matrix (" + meta + ")";
    // One recording, one depth scale and one camera: every frame's meta.mat must agree.
    for (const auto& f : plan.frames) {
      if (f.meta == meta) continue;
      const YcbMeta o = readYcbMeta(f.meta);
      if (o.factorDepth != m.factorDepth)
        throw BadInputError(f.meta, "factor_depth " + std::to_string(o.factorDepth) + " differs from " +
                                        std::to_string(m.factorDepth) + " in " + meta +
                                        ": a recording has one depth scale");
      if (o.k.fx != m.k.fx || o.k.fy != m.k.fy || o.k.cx != m.k.cx || o.k.cy != m.k.cy)
        throw BadInputError(f.meta, "intrinsic_matrix differs from the one in " + meta +
                                        ": a recording has one camera (import each camera's frames separately)");
    }
    std::ostringstream note;
    note << "YCB-Video frames: depth = value / factor_depth (" << m.factorDepth << ") and the camera from the "
         << plan.frames.size() << " -meta.mat files (all agree)";
    plan.notes.push_back(note.str());
  }
  if (!file.empty()) {
    const auto f = importers::readIntrinsicsFile(file, w, h, cw, ch);
    if (f.depth) depth = sized(*f.depth, w, h, file, plan.frames.empty() ? std::string() : plan.frames.front().depth);
    if (f.colour) colour = f.colour;
    if (f.metresPerUnit) fileScale = f.metresPerUnit;
    plan.intrinsicsSource = f.description + " (" + file + ")";
  }
  if (opt.intrinsics) {
    depth = CameraModel("tof", w, h, *opt.intrinsics);
    plan.intrinsicsSource = "given by the user";
  }
  if (!depth) depth = defaultCamera(w, h, plan);
  plan.info.rig.tof = CameraModel("tof", w, h, depth->intrinsics(), depth->distortion());
  if (cw > 0) {
    ColourCamera c;
    if (colour) {
      c = *colour;
      c.camera = CameraModel("colour", cw, ch, colour->camera.intrinsics(), colour->camera.distortion());
      if (colour->camera.width() && (colour->camera.width() != cw || colour->camera.height() != ch))
        throw BadInputError(file, "the colour intrinsics are for " + std::to_string(colour->camera.width()) + "x" +
                                      std::to_string(colour->camera.height()) + " images, the colour images are " +
                                      std::to_string(cw) + "x" + std::to_string(ch) + " (" +
                                      (plan.frames.empty() ? std::string() : plan.frames.front().colour) +
                                      "): intrinsics of another camera or mode");
      if (plan.format == "azure-kinect" || plan.format == "nyu") plan.colourRegisteredToDepth = false;
    } else {
      // Registered RGB-D: colour on the depth grid, the same camera (scaled if the size differs).
      const Intrinsics k = depth->intrinsics();
      const double sx = static_cast<double>(cw) / w, sy = static_cast<double>(ch) / h;
      c.camera = CameraModel("colour", cw, ch, {k.fx * sx, k.fy * sy, (k.cx + 0.5) * sx - 0.5, (k.cy + 0.5) * sy - 0.5},
                             depth->distortion());
      if (cw != w || ch != h)
        plan.notes.push_back("colour is " + std::to_string(cw) + "x" + std::to_string(ch) + ", depth " + std::to_string(w) +
                             "x" + std::to_string(h) + ", and there is no colour calibration: assuming both see the "
                             "same field of view");
    }
    plan.info.rig.colour = {c};
  }
  plan.info.rig.name = plan.info.name;
  plan.info.rig.validate(plan.source);
}

}  // namespace

// ---------------------------------------------------------------------------- plan

namespace {

/// An Azure Kinect .mkv: one frame per depth image, its IR image as the amplitude, the colour
/// image nearest in time; cameras from the file's calibration attachment (or the options).
void planAzureMkv(ImportPlan& plan, const ImportOptions& opt) {
  const std::string& file = plan.source;
  if (!fs::is_regular_file(file)) throw BadInputError(file, "an Azure Kinect recording is one .mkv file; this is a folder");
  const importers::MkvLayout l = importers::scanAzureMkv(file);
  const int cw = l.hasColour ? l.colourWidth : 0, ch = l.hasColour ? l.colourHeight : 0;
  checkFrameSizeBound(file, l.depthWidth, l.depthHeight, false, "the DEPTH track's");
  if (l.hasColour) checkFrameSizeBound(file, cw, ch, true, "the COLOR track's");
  importers::IntrinsicsFile cams;
  if (!opt.intrinsicsFile.empty()) {
    cams = importers::readIntrinsicsFile(opt.intrinsicsFile, l.depthWidth, l.depthHeight, cw, ch);
    plan.intrinsicsSource = cams.description + ", from " + opt.intrinsicsFile;
  } else if (!l.calibrationJson.empty()) {
    cams = importers::readAzureCalibration(l.calibrationJson, file + " (calibration.json attachment)", l.depthWidth,
                                           l.depthHeight, cw, ch);
    plan.intrinsicsSource = cams.description + ", from the recording's calibration.json attachment";
  } else if (!opt.intrinsics) {
    throw BadInputError(file, "has no calibration.json attachment; give the cameras (tofcli import --intrinsics FILE or --fx-fy-cx-cy)");
  }
  if (opt.intrinsics) {
    cams.depth = CameraModel("tof", l.depthWidth, l.depthHeight, *opt.intrinsics);
    plan.intrinsicsSource = "given by the user";
  }
  if (!cams.depth) throw BadInputError(file, "the calibration describes no depth camera");
  plan.info.rig.name = plan.info.name;
  plan.info.rig.tof = *cams.depth;
  plan.info.rig.colour.clear();
  if (l.hasColour) {
    if (!cams.colour)
      plan.notes.push_back("the calibration has no colour camera: the colour track is left out");
    else
      plan.info.rig.colour = {*cams.colour};
  }
  plan.info.rig.validate(file);
  plan.colourRegisteredToDepth = false;
  plan.info.hasAmplitude = l.hasIr;
  plan.depth = {DepthCoding::Linear, opt.depthScale ? *opt.depthScale : 0.001};
  int withoutColour = 0;
  for (size_t i = 0; i < l.captures.size(); ++i) {
    const importers::MkvCapture& c = l.captures[i];
    if (!plan.info.rig.colour.empty() && c.colourNs < 0) {
      ++withoutColour;  // a frame of a recording with colour needs its colour image
      continue;
    }
    ImportFrameSource f;
    f.key = std::to_string(i);
    f.depth = file;
    f.tofTimestampNs = c.depthNs;
    f.colourTimestampNs = c.colourNs < 0 ? c.depthNs : c.colourNs;
    plan.frames.push_back(std::move(f));
  }
  if (withoutColour > 0)
    plan.notes.push_back(std::to_string(withoutColour) + " depth images have no colour image within half a frame and are left out");
  if (l.unpairedColour > 0) plan.notes.push_back(std::to_string(l.unpairedColour) + " colour images have no depth image near them");
  if (plan.frames.empty()) throw BadInputError(file, "no complete frames to import (see the notes)");
  if (opt.maxFrames > 0 && plan.frames.size() > static_cast<size_t>(opt.maxFrames)) {
    plan.notes.push_back("importing the first " + std::to_string(opt.maxFrames) + " of " + std::to_string(plan.frames.size()) +
                         " frames");
    plan.frames.resize(static_cast<size_t>(opt.maxFrames));
  }
}

}  // namespace

ImportPlan planImport(const std::string& source, const ImportOptions& opt) {
  if (!fs::exists(source)) throw FileNotFoundError(source, "nothing to import here: no such file or folder");
  if (!(opt.framesPerSecond > 0)) throw InvalidArgumentError("the frame rate must be positive");
  if (!(opt.maxTimeGapS >= 0)) throw InvalidArgumentError("the maximum time gap must be 0 or more");
  if (opt.depthScale && !(*opt.depthScale > 0)) throw InvalidArgumentError("the depth scale must be positive");
  ImportPlan plan;
  plan.source = source;
  plan.format = opt.format == "auto" ? detectFormat(source) : opt.format;
  const auto& formats = importFormats();
  const auto known = std::find_if(formats.begin(), formats.end(), [&](const auto& f) { return f.id == plan.format; });
  if (known == formats.end()) {
    std::string list;
    for (const auto& f : formats) list += (list.empty() ? "" : ", ") + f.id;
    throw InvalidArgumentError("unknown import format '" + plan.format + "' (known: auto, " + list + ")");
  }
  plan.formatDescription = known->description;
  const std::string folder = fs::is_directory(source) ? source : fs::path(source).parent_path().string();
  // A folder's name, or a file's without its extension ("recording.mkv" -> "recording").
  const fs::path absoluteSource = fs::path(fs::absolute(source)).lexically_normal();
  plan.info.name = !opt.name.empty()               ? opt.name
                   : fs::is_regular_file(source) ? absoluteSource.stem().string()
                                                 : absoluteSource.filename().string();
  if (plan.info.name.empty() || plan.info.name == ".")
    plan.info.name = fs::absolute(source).lexically_normal().parent_path().filename().string();
  plan.info.description = "imported from " + source + " (" + plan.format + ")";
  plan.info.hasAmplitude = false;
  std::string objectName;  // Washington masks: the category, from the folder name ("apple_1" -> "apple")
  {
    std::string f = fs::absolute(folder).lexically_normal().filename().string();
    const size_t u = f.find_last_of('_');
    if (u != std::string::npos && u + 1 < f.size() && std::isdigit(static_cast<unsigned char>(f[u + 1]))) f = f.substr(0, u);
    objectName = f;
  }

  if (plan.format == "azure-mkv") {
    planAzureMkv(plan, opt);
    return plan;
  }

  // ---- which files make the frames
  if (plan.format == "pcd") {
    std::vector<std::string> clouds;
    if (fs::is_regular_file(source)) {
      clouds.push_back(source);
    } else {
      const auto files = matchFiles(folder, "*.pcd");
      for (const auto& k : sortedKeys(files)) clouds.push_back(files.at(k));
    }
    if (clouds.empty()) throw BadInputError(source, "no .pcd files here");
    bool named = true;
    for (const auto& c : clouds) named = named && importers::timestampFromName(fs::path(c).stem().string()).has_value();
    for (size_t i = 0; i < clouds.size(); ++i) {
      ImportFrameSource f;
      f.key = fs::path(clouds[i]).stem().string();
      f.cloud = clouds[i];
      f.tofTimestampNs = f.colourTimestampNs =
          named ? *importers::timestampFromName(f.key) : secondsToNs(static_cast<double>(i) / opt.framesPerSecond);
      plan.frames.push_back(std::move(f));
    }
  } else if (plan.format == "tum") {
    planTum(plan, folder, opt);
  } else if (plan.format == "images" && opt.depthPattern.empty() && planFromMatchFile(plan, folder, opt.framesPerSecond)) {
    // Redwood: pairs from rgbd.match
  } else {
    std::string where = folder;
    Layout l = findLayout(where, plan.format, opt);
    if (l.depth.files.empty() && opt.depthPattern.empty()) {
      // Frames may sit one folder down (derived_frames/, the sensor tool's output folder).
      for (const auto& entry : fs::directory_iterator(folder))
        if (entry.is_directory()) {
          Layout sub = findLayout(entry.path().string(), plan.format, opt);
          if (!sub.depth.files.empty()) {
            l = std::move(sub);
            where = entry.path().string();
            break;
          }
        }
    }
    if (l.depth.files.empty())
      throw UnsupportedFormatError(
          source,
          "no recognisable recording here: no depth images (looked for depth/*.png, "
          "*_depth.png, *-depth.png, depth_*.png, .tiff, .npy, .exr ...; formats: tum, images, azure-kinect, pcd, nyu, "
          "sun, washington; give the depth files as a pattern such as \"*_d.png\")");
    if (plan.format == "nyu" && l.depth.pattern == "d-*.pgm" && !opt.matchByIndex)
      planNyuTimes(plan, l, opt);
    else
      pairFrames(plan, l, opt.matchByIndex, opt.framesPerSecond);
    // YCB-Video: <key>-meta.mat beside <key>-depth.png holds the depth scale and the camera.
    if (l.depth.pattern.rfind("*-depth.", 0) == 0 && !plan.frames.empty()) {
      auto metaOf = [](const ImportFrameSource& f) {
        return (fs::path(f.depth).parent_path() / (f.key + "-meta.mat")).string();
      };
      if (fs::is_regular_file(metaOf(plan.frames.front())))
        for (auto& f : plan.frames) f.meta = metaOf(f);
    }
  }
  if (plan.frames.empty()) throw BadInputError(source, "no complete frames to import (see the notes: " +
                                                           (plan.notes.empty() ? std::string("none") : plan.notes.back()) + ")");
  if (opt.maxFrames > 0 && plan.frames.size() > static_cast<size_t>(opt.maxFrames)) {
    plan.notes.push_back("importing the first " + std::to_string(opt.maxFrames) + " of " +
                         std::to_string(plan.frames.size()) + " frames");
    plan.frames.resize(static_cast<size_t>(opt.maxFrames));
  }

  // ---- every file there?
  for (const auto& f : plan.frames)
    for (const std::string* p : {&f.depth, &f.amplitude, &f.confidence, &f.colour, &f.labels, &f.cloud, &f.meta})
      if (!p->empty() && !fs::is_regular_file(*p)) throw FileNotFoundError(*p, "listed for frame " + f.key + " but missing");

  // ---- the first frame gives the sizes; streams and depth convention
  const ImportFrameSource& first = plan.frames.front();
  int w = 0, h = 0, cw = 0, ch = 0;
  std::optional<CameraModel> fitted;
  cv::Mat firstRawDepth;  // 16-bit integer depth of the first frame, for the range check
  if (plan.format == "pcd") {
    const auto header = importers::checkPcd(first.cloud);
    checkFrameSizeBound(first.cloud, header.width, header.height, false, "the organized cloud's");
    const importers::PcdFrame pf = importers::loadPcdFrame(first.cloud);
    w = pf.depth.cols;
    h = pf.depth.rows;
    if (!pf.colour.empty()) cw = w, ch = h;
    plan.info.hasAmplitude = !pf.amplitude.empty();
    double rms = 0;
    const Intrinsics k = importers::fitPinhole(pf.points, rms);
    fitted = CameraModel("tof", w, h, k);
    std::ostringstream s;
    s.precision(4);
    s << "recovered from the organized cloud (least squares, " << rms << " px RMS)";
    plan.intrinsicsSource = s.str();
    if (rms > 0.5)
      plan.notes.push_back("the cloud's points do not project onto their grid positions like a pinhole camera (" +
                           std::to_string(rms) + " px RMS): depth and intrinsics are approximate");
    for (const auto& f : plan.frames) {
      const auto hf = importers::checkPcd(f.cloud);
      if (hf.width != header.width || hf.height != header.height)
        throw BadInputError(f.cloud, "is " + std::to_string(hf.width) + "x" + std::to_string(hf.height) + ", the first cloud " +
                                         std::to_string(header.width) + "x" + std::to_string(header.height) +
                                         ": mismatched sizes within one recording");
    }
  } else {
    // Sizes from the headers first: a frame too large is refused before it is decoded, and
    // mixed resolutions before anything is converted.
    const cv::Size depthSize = frameImageSize(first.depth, "depth");
    checkFrameSizeBound(first.depth, depthSize.width, depthSize.height, false, "depth");
    cv::Size colourSize;
    if (!first.colour.empty()) {
      colourSize = frameImageSize(first.colour, "colour");
      checkFrameSizeBound(first.colour, colourSize.width, colourSize.height, true, "colour");
    }
    checkFrameSizes(plan, depthSize, colourSize);
    std::string how;
    const cv::Mat d = readRawDepth(first.depth, &how);
    w = d.cols;
    h = d.rows;
    if (!first.colour.empty()) {
      const cv::Mat c = readColour(first.colour);
      cw = c.cols;
      ch = c.rows;
    }
    if (d.type() == CV_16UC1) firstRawDepth = d;
    plan.info.hasAmplitude = !first.amplitude.empty();
    plan.info.hasConfidence = !first.confidence.empty();
    if (plan.format == "nyu")
      plan.depth = {DepthCoding::NyuDisparity, 0};
    else if (plan.format == "sun")
      plan.depth = {DepthCoding::SunBitRotated, 0.001};
    else if (plan.format == "tum")
      plan.depth = {DepthCoding::Linear, 1.0 / 5000.0};
    else
      plan.depth = {DepthCoding::Linear, 0.001};
    if (!how.empty())
      plan.notes.push_back(how);
    else if (d.type() == CV_32FC1)
      plan.notes.push_back("depth images are 32-bit float: read as metres");
  }
  std::optional<double> fileScale;
  if (fitted) {
    plan.info.rig.tof = *fitted;
    if (cw > 0) plan.info.rig.colour = {ColourCamera{CameraModel("colour", cw, ch, fitted->intrinsics()), Eigen::Isometry3d::Identity()}};
    plan.info.rig.name = plan.info.name;
    if (opt.intrinsics || !opt.intrinsicsFile.empty()) planCameras(plan, opt, folder, w, h, cw, ch, fileScale);
    plan.info.rig.validate(plan.source);
  } else {
    planCameras(plan, opt, folder, w, h, cw, ch, fileScale);
  }
  if (fileScale && plan.depth.coding == DepthCoding::Linear) plan.depth.metresPerUnit = *fileScale;
  if (opt.depthScale) {
    if (plan.depth.coding != DepthCoding::Linear)
      throw InvalidArgumentError("a depth scale applies to linear depth images; the " + plan.format +
                                 " format encodes depth its own way");
    plan.depth.metresPerUnit = *opt.depthScale;
  }
  if (!firstRawDepth.empty() && plan.depth.coding == DepthCoding::Linear) warnIfEightBitDepth(plan, firstRawDepth);
  plan.radialDistance = opt.radialDistance;
  if (opt.radialDistance && plan.format == "pcd")
    throw InvalidArgumentError("radial distance applies to depth images; a cloud's z is already depth");
  for (const auto& f : plan.frames)
    if (!f.labels.empty()) {
      if (plan.format == "cleargrasp" && opt.depthPattern.empty())
        plan.notes.push_back("ClearGrasp: the raw D435 depth (holes where the transparent objects are); the opaque "
                             "replicas' depth, the dataset's truth, imports with --depth \"*-opaque-depth-img.exr\"");
      planLabels(plan, opt, plan.format == "washington"   ? objectName
                            : plan.format == "cleargrasp" ? std::string("transparent object")
                                                          : std::string());
      break;
    }
  return plan;
}

// ---------------------------------------------------------------------------- frames

Frame loadImportedFrame(const ImportPlan& plan, int i) {
  if (i < 0 || static_cast<size_t>(i) >= plan.frames.size())
    throw InvalidArgumentError("frame " + std::to_string(i) + " is outside the import's 0.." +
                               std::to_string(static_cast<long>(plan.frames.size()) - 1));
  const ImportFrameSource& s = plan.frames[static_cast<size_t>(i)];
  const CameraModel& tof = plan.info.rig.tof;
  const int w = tof.width(), h = tof.height();
  auto checkGrid = [&](const cv::Mat& m, const std::string& path, const char* what) {
    if (m.cols != w || m.rows != h)
      throw BadInputError(path, std::string(what) + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                    ", the recording's depth images are " + std::to_string(w) + "x" + std::to_string(h) +
                                    ": mismatched image sizes within one recording");
  };
  Frame f;
  f.tofTimestampNs = s.tofTimestampNs;
  if (plan.format == "azure-mkv") {
    const bool colour = !plan.info.rig.colour.empty();
    const importers::MkvImages m = importers::readAzureMkvCapture(s.depth, {s.tofTimestampNs, colour ? s.colourTimestampNs : -1});
    checkGrid(m.depth, s.depth, "depth image");
    f.depth = decodeDepth(m.depth, plan.depth);
    if (plan.info.hasAmplitude) f.amplitude = m.ir;
    if (colour) {
      const CameraModel& cam = plan.info.rig.colour[0].camera;
      if (m.colour.cols != cam.width() || m.colour.rows != cam.height())
        throw BadInputError(s.depth, "the colour image at " + std::to_string(static_cast<double>(s.colourTimestampNs) * 1e-9) +
                                         " s is " + std::to_string(m.colour.cols) + "x" + std::to_string(m.colour.rows) +
                                         ", the recording's colour camera " + std::to_string(cam.width()) + "x" +
                                         std::to_string(cam.height()));
      f.colour.push_back(m.colour);
      f.colourTimestampNs.push_back(s.colourTimestampNs);
    }
    return f;
  }
  if (!s.cloud.empty()) {
    importers::PcdFrame pf = importers::loadPcdFrame(s.cloud);
    checkGrid(pf.depth, s.cloud, "the cloud");
    f.depth = pf.depth;
    if (plan.info.hasAmplitude) {
      if (pf.amplitude.empty()) throw BadInputError(s.cloud, "has no intensity field, the first cloud had one");
      f.amplitude = pf.amplitude;
    }
    if (!plan.info.rig.colour.empty()) {
      if (pf.colour.empty()) throw BadInputError(s.cloud, "has no rgb field, the first cloud had one");
      f.colour.push_back(pf.colour);
      f.colourTimestampNs.push_back(s.colourTimestampNs);
    }
    return f;
  }
  const cv::Mat raw = readRawDepth(s.depth);
  checkGrid(raw, s.depth, "depth image");
  if (raw.type() == CV_32FC1) {
    // Metres; 0, negative, NaN, infinite and from half float's largest value (65504) on invalid:
    // renderers write 1e10 or inf where a ray hit nothing.
    f.depth = raw.clone();
    for (int y = 0; y < f.depth.rows; ++y) {
      float* row = f.depth.ptr<float>(y);
      for (int x = 0; x < f.depth.cols; ++x)
        if (!(row[x] > 0.0f && row[x] < kFarInvalidM)) row[x] = NAN;
    }
  } else {
    f.depth = decodeDepth(raw, plan.depth);
  }
  if (plan.radialDistance) {
    // Distance along the ray to z: divide by the length of the ray through the pixel (z = 1).
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float& d = f.depth.at<float>(y, x);
        if (std::isfinite(d)) d = static_cast<float>(d / tof.ray(Eigen::Vector2d(x, y)).norm());
      }
  }
  auto grey16 = [&](const std::string& path, const char* what) {
    const bool npy = extensionOf(path) == ".npy";
    cv::Mat a = npy ? readNpyImage(path) : readImageChecked(path, {0, 0, -1, what});
    if (a.type() == CV_8UC1) a.convertTo(a, CV_16U, 257.0);
    if (a.type() != CV_16UC1 && npy)
      throw BadInputError(path,
                          std::string(what) + " array is " + npyTypeName(a.type()) + "; expected uint8 or uint16");
    if (a.type() != CV_16UC1)
      throw BadInputError(path, std::string(what) + " image is " + describeImageType(a.type()) + "; expected 8 or 16-bit grey");
    checkGrid(a, path, what);
    return a;
  };
  if (plan.info.hasAmplitude) {
    if (s.amplitude.empty()) throw BadInputError(s.depth, "has no amplitude image, the first frame had one");
    f.amplitude = grey16(s.amplitude, "amplitude");
  }
  if (plan.info.hasConfidence) {
    if (s.confidence.empty()) throw BadInputError(s.depth, "has no confidence image, the first frame had one");
    f.confidence = grey16(s.confidence, "confidence");
  }
  if (!plan.info.rig.colour.empty()) {
    const CameraModel& cam = plan.info.rig.colour[0].camera;
    if (s.colour.empty()) throw BadInputError(s.depth, "has no colour image, the first frame had one");
    cv::Mat c = readColour(s.colour);
    if (c.cols != cam.width() || c.rows != cam.height())
      throw BadInputError(s.colour, "colour image is " + std::to_string(c.cols) + "x" + std::to_string(c.rows) +
                                        ", the first frame's is " + std::to_string(cam.width()) + "x" +
                                        std::to_string(cam.height()) + ": mismatched image sizes within one recording");
    f.colour.push_back(c);
    f.colourTimestampNs.push_back(s.colourTimestampNs);
  }
  if (plan.info.hasGroundTruth) {
    if (s.labels.empty()) throw BadInputError(s.depth, "has no label image, the first frame had one");
    const cv::Mat m = readLabelImage(s.labels, nullptr);
    checkGrid(m, s.labels, "label image");
    cv::Mat m16;
    m.convertTo(m16, CV_16U);
    f.groundTruth.create(h, w, CV_16UC1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int v = m16.at<std::uint16_t>(y, x);
        const auto it = plan.labelClass.find(v);
        if (it == plan.labelClass.end())
          throw BadInputError(s.labels, "label value " + std::to_string(v) + " at pixel (" + std::to_string(x) + ", " +
                                            std::to_string(y) + ") has no class (add it to the class file)");
        f.groundTruth.at<std::uint16_t>(y, x) = it->second;
      }
  }
  return f;
}

void importRecording(const ImportPlan& plan, const std::string& folder, bool overwrite, const JobControl& job) {
  RecordingInfo info = plan.info;
  info.depthEncoding = DepthEncoding::Float32Tiff;  // lossless whatever the source's scale
  info.colourEncoding = ColourEncoding::Png;
  RecordingWriter writer(folder, info, overwrite);  // checks the target before any work
  const long n = static_cast<long>(plan.frames.size());
  for (long i = 0; i < n; ++i) {
    job.checkCancelled();
    job.report(i, n, "importing frames");
    writer.addFrame(loadImportedFrame(plan, static_cast<int>(i)));
  }
  job.checkCancelled();
  writer.commit();
  job.report(n, n, "importing frames");
}

std::string describePlan(const ImportPlan& plan) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  const CameraModel& t = plan.info.rig.tof;
  s << "format:      " << plan.format << " (" << plan.formatDescription << ")\n";
  s << "source:      " << plan.source << "\n";
  s << "frames:      " << plan.frames.size() << "\n";
  s << "depth:       " << t.width() << "x" << t.height();
  if (plan.frames.front().cloud.empty()) {
    // Float images (OpenEXR always, TIFF and .npy when float) hold metres; the convention is for integer ones.
    const std::string ext = extensionOf(plan.frames.front().depth);
    if (ext == ".exr")
      s << ", metres (OpenEXR float)";
    else if (ext == ".tiff" || ext == ".tif" || ext == ".npy")
      s << ", " << plan.depth.describe() << " if integer, metres if float";
    else
      s << ", " << plan.depth.describe();
  }
  s << "\n";
  s << "intrinsics:  fx " << t.intrinsics().fx << "  fy " << t.intrinsics().fy << "  cx " << t.intrinsics().cx << "  cy "
    << t.intrinsics().cy << (t.distortion().isZero() ? "" : "  (with distortion)") << "\n";
  s << "             " << plan.intrinsicsSource << "\n";
  if (plan.radialDistance) s << "             distances along each pixel's ray, converted to z\n";
  s << "amplitude:   " << (plan.info.hasAmplitude ? "yes" : "none") << (plan.info.hasConfidence ? ", confidence: yes" : "")
    << "\n";
  if (plan.info.rig.colour.empty()) {
    s << "colour:      none\n";
  } else {
    const auto& c = plan.info.rig.colour[0];
    s << "colour:      " << c.camera.width() << "x" << c.camera.height() << ", fx " << c.camera.intrinsics().fx << ", "
      << (plan.colourRegisteredToDepth ? "registered to depth" : "own camera, pose from the calibration") << "\n";
  }
  if (plan.info.hasGroundTruth) {
    s << "labels:      ";
    for (const auto& c : plan.info.classes.classes()) s << c.id << " " << c.name << "  ";
    s << "\n";
  }
  if (!plan.frames.empty() && plan.frames.size() > 1) {
    const double span = (plan.frames.back().tofTimestampNs - plan.frames.front().tofTimestampNs) / 1e9;
    s << "duration:    " << span << " s\n";
  }
  for (const auto& n : plan.notes) s << "note:        " << n << "\n";
  return s.str();
}

}  // namespace tof

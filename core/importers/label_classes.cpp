#include "core/importers/label_classes.h"

#include <algorithm>
#include <cstdint>
#include <set>
#include <sstream>
#include <vector>

#include "core/error/errors.h"
#include "core/importers/format_importer.h"
#include "core/importers/image_frames.h"
#include "core/serial/atomic_file.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"
#include "core/serial/utf8.h"

namespace tof::importers {

std::map<int, std::string> readClassFile(const std::string& path) try {
  std::map<int, std::string> out;
  const std::string text = serial::readFileBytes(path);
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    const nlohmann::json j = serial::readJsonFile(path);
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
      if (const std::string why = serial::notUtf8(name); !why.empty())
        throw BadInputError(path + ":" + std::to_string(number), "the class name " + why + "; save the file as UTF-8");
      out[value] = name;
    }
  }
  for (const auto& [v, n] : out)
    if (v < 0 || v > 65535) throw BadInputError(path, "label value " + std::to_string(v) + " is outside 0..65535");
  if (out.empty()) throw BadInputError(path, "the class file names no classes");
  return out;
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(path, e);
}

namespace {

bool meansUnlabelled(const std::string& name) {
  std::string l = name;
  std::transform(l.begin(), l.end(), l.begin(), ::tolower);
  return l.empty() || l == "unlabelled" || l == "unlabeled" || l == "void" || l == "ignore";
}

}  // namespace

void planLabels(ImportPlan& plan, const ImportOptions& opt, const std::string& maskClassName) {
  std::map<int, std::string> names;
  std::vector<labels::Rgb> palette;
  if (!opt.classFile.empty()) {
    names = readClassFile(opt.classFile);
  } else {
    // No class file: the values found in the label images are the classes.
    std::set<int> values;
    for (const auto& f : plan.frames) {
      std::vector<labels::Rgb> pal;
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
        names[v] = v == 0 ? "background" : (maskClassName.empty() ? "object" : maskClassName);
      else
        names[v] = v == 0 ? "unlabelled" : "class " + std::to_string(v);
    }
    if (mask)
      plan.note(Text("label images are masks: 0 is \"background\", %1 \"%2\" (give a class file to name them otherwise)",
                     {Text::verbatim(std::to_string(*values.rbegin())), Text::verbatim(names.rbegin()->second)}));
  }
  std::uint16_t next = 1;
  for (const auto& [value, name] : names) {
    if (meansUnlabelled(name)) {
      plan.labelClass[value] = labels::kUnlabelled;
      continue;
    }
    const labels::Rgb colour = static_cast<size_t>(value) < palette.size() ? palette[static_cast<size_t>(value)]
                                                                   : labels::distinctClassColour(next - 1u);
    if (auto existing = plan.info.classes.idOf(name)) {
      plan.labelClass[value] = *existing;  // two values, one class
      continue;
    }
    plan.info.classes.add(labels::ClassInfo{next, name, colour});
    plan.labelClass[value] = next++;
  }
  plan.info.hasGroundTruth = true;
}

cv::Mat labelsAsClasses(const ImportPlan& plan, const cv::Mat& labels, const std::string& path) {
  cv::Mat m16;
  labels.convertTo(m16, CV_16U);
  cv::Mat out(labels.rows, labels.cols, CV_16UC1);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int v = m16.at<std::uint16_t>(y, x);
      const auto it = plan.labelClass.find(v);
      if (it == plan.labelClass.end())
        throw BadInputError(path, "label value " + std::to_string(v) + " at pixel (" + std::to_string(x) + ", " +
                                      std::to_string(y) + ") has no class (add it to the class file)");
      out.at<std::uint16_t>(y, x) = it->second;
    }
  return out;
}

void FormatImporter::planLabels(ImportPlan& plan, const ImportContext& context) const {
  importers::planLabels(plan, context.options, {});
}

}  // namespace tof::importers

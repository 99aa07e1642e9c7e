// tofcli model-info: what a model's forest uses (core/forest/model_info.h): the node functions
// its split nodes chose, by feature group (kind and radius), kind, channel, function and depth,
// and the depths at which its leaves end; as text, JSON and CSV.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/tofcli/cli_common.h"
#include "core/error/errors.h"
#include "core/forest/model_file.h"
#include "core/forest/model_info.h"
#include "core/serial/atomic_file.h"

namespace fs = std::filesystem;

namespace tofcli {
namespace {

using tof::forest::ModelInfo;
using tof::forest::UsageRow;

constexpr const char* kNotKept =
    "information gain per split and training pixels per leaf: not kept (a model trained before 2026-12-24)";

void printTable(const char* title, const std::vector<UsageRow>& rows, const ModelInfo& info) {
  if (info.hasGain)
    std::printf("\n%s\n  %-22s %7s %6s %8s %6s  splits per depth 0..%d\n", title, "", "splits", "share", "gain", "share",
                info.deepestLeaf - 1);
  else
    std::printf("\n%s\n  %-22s %7s %6s  splits per depth 0..%d\n", title, "", "splits", "share", info.deepestLeaf - 1);
  for (const UsageRow& r : rows) {
    std::string perDepth;
    for (long n : r.perDepth) perDepth += " " + std::to_string(n);
    const double share = info.splitNodes ? 100.0 * static_cast<double>(r.splits) / static_cast<double>(info.splitNodes) : 0.0;
    if (info.hasGain)
      std::printf("  %-22s %7ld %5.1f%% %8.4f %5.1f%% %s\n", r.key.c_str(), r.splits, share, r.gain,
                  info.totalGain > 0 ? 100.0 * r.gain / info.totalGain : 0.0, perDepth.c_str());
    else
      std::printf("  %-22s %7ld %5.1f%% %s\n", r.key.c_str(), r.splits, share, perDepth.c_str());
  }
}

void printText(const std::string& path, const tof::forest::PixelModel& m, const ModelInfo& info) {
  std::printf("model %s: %d tree(s), maximum depth %d, %d classes, features %s\n", fs::path(path).filename().string().c_str(),
              info.trees, info.maxDepthSetting, m.classCount(), m.spec.describe().c_str());
  std::printf("split nodes %ld (node functions kept: %zu), leaves %ld, deepest leaf at depth %d\n", info.splitNodes,
              m.functions.size(), info.leaves, info.deepestLeaf);
  if (info.hasGain)
    std::printf("information gain: %.4f bits per tree in all (each split's gain times its share of the tree's training "
                "pixels, summed, mean over trees)\n",
                info.totalGain);
  else
    std::printf("%s\n", kNotKept);
  printTable("Split nodes by feature group (kind and selection radius)", info.byGroup, info);
  printTable("By channel", info.byChannel, info);
  printTable("By function", info.byFunction, info);
  std::printf("\nBy depth\n  %5s %7s %7s%s\n", "depth", "splits", "leaves", info.hasGain ? "     gain" : "");
  for (size_t d = 0; d < info.leafDepths.size(); ++d) {
    std::printf("  %5zu %7ld %7ld", d, d < info.splitsPerDepth.size() ? info.splitsPerDepth[d] : 0L, info.leafDepths[d]);
    if (info.hasGain) std::printf(" %8.4f", d < info.gainPerDepth.size() ? info.gainPerDepth[d] : 0.0);
    std::printf("\n");
  }
  if (info.hasLeafPixels) {
    std::vector<long> sorted = info.leafPixels;
    std::sort(sorted.begin(), sorted.end());
    std::printf("\nTraining pixels per leaf: median %ld, smallest %ld, largest %ld\n  %-13s %7s\n", sorted[sorted.size() / 2],
                sorted.front(), sorted.back(), "pixels", "leaves");
    for (size_t k = 0; k < info.leafPixelHistogram.size(); ++k)
      std::printf("  %-13s %7ld\n", (std::to_string(1L << k) + "-" + std::to_string((2L << k) - 1)).c_str(), info.leafPixelHistogram[k]);
  }
}

nlohmann::json rowsJson(const std::vector<UsageRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const UsageRow& r : rows)
    out.push_back({{"key", r.key}, {"splits", r.splits}, {"perDepth", r.perDepth}, {"gain", r.gain}, {"gainPerDepth", r.gainPerDepth}});
  return out;
}

std::string jsonText(const std::string& path, const tof::forest::PixelModel& m, const ModelInfo& info) {
  nlohmann::json splits = nlohmann::json::array();
  for (const auto& s : info.splits)
    splits.push_back({{"tree", s.tree}, {"node", s.node}, {"depth", s.depth}, {"function", s.function},
                      {"kind", tof::features::kindName(s.kind)}, {"radius", s.radius}, {"channel", s.channel},
                      {"channelName", tof::forest::channelName(s.kind, s.channel, s.fn)},
                      {"fn", tof::features::functionName(s.fn)}, {"threshold", s.threshold},
                      {"gain", std::isfinite(s.gain) ? nlohmann::json(s.gain) : nlohmann::json()},
                      {"samples", s.samples >= 0 ? nlohmann::json(s.samples) : nlohmann::json()},
                      {"description", tof::features::describe(m.functions[static_cast<size_t>(s.function)])}});
  nlohmann::json classes = nlohmann::json::array();
  for (const auto& c : m.classes.classes()) classes.push_back(c.name);
  const nlohmann::json j = {{"format", "tofworkbench.model-info"},
                            {"version", 1},
                            {"model", path},
                            {"classes", classes},
                            {"features", m.spec.describe()},
                            {"trees", info.trees},
                            {"maxDepth", info.maxDepthSetting},
                            {"splitNodes", info.splitNodes},
                            {"leaves", info.leaves},
                            {"deepestLeaf", info.deepestLeaf},
                            {"hasGain", info.hasGain},
                            {"hasLeafPixels", info.hasLeafPixels},
                            {"splitsPerDepth", info.splitsPerDepth},
                            {"leafDepths", info.leafDepths},
                            {"totalGain", info.totalGain},
                            {"gainPerDepth", info.gainPerDepth},
                            {"leafPixels", info.leafPixels},
                            {"leafPixelHistogram", info.leafPixelHistogram},
                            {"byGroup", rowsJson(info.byGroup)},
                            {"byKind", rowsJson(info.byKind)},
                            {"byChannel", rowsJson(info.byChannel)},
                            {"byFunction", rowsJson(info.byFunction)},
                            {"splits", splits}};
  return j.dump(2) + "\n";
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// Long form, one count a row: table,key,depth,count (depth "all" for a row's total).
std::string csvText(const ModelInfo& info) {
  std::ostringstream out;
  out << "table,key,depth,count\n";
  auto rows = [&](const char* table, const std::vector<UsageRow>& rs) {
    for (const UsageRow& r : rs) {
      out << table << ',' << csvField(r.key) << ",all," << r.splits << '\n';
      for (size_t d = 0; d < r.perDepth.size(); ++d) out << table << ',' << csvField(r.key) << ',' << d << ',' << r.perDepth[d] << '\n';
    }
    if (!info.hasGain) return;
    for (const UsageRow& r : rs) {  // the same rows' gains: table "<table>-gain", bits per tree
      out << table << "-gain," << csvField(r.key) << ",all," << r.gain << '\n';
      for (size_t d = 0; d < r.gainPerDepth.size(); ++d) out << table << "-gain," << csvField(r.key) << ',' << d << ',' << r.gainPerDepth[d] << '\n';
    }
  };
  rows("group", info.byGroup);
  rows("kind", info.byKind);
  rows("channel", info.byChannel);
  rows("function", info.byFunction);
  for (size_t d = 0; d < info.splitsPerDepth.size(); ++d) out << "depth,splits," << d << ',' << info.splitsPerDepth[d] << '\n';
  for (size_t d = 0; d < info.leafDepths.size(); ++d) out << "depth,leaves," << d << ',' << info.leafDepths[d] << '\n';
  if (info.hasGain)
    for (size_t d = 0; d < info.gainPerDepth.size(); ++d) out << "depth,gain," << d << ',' << info.gainPerDepth[d] << '\n';
  // Leaves by their training pixels: key "2^k" counts leaves of 2^k .. 2^(k+1) - 1 pixels.
  for (size_t k = 0; k < info.leafPixelHistogram.size(); ++k) out << "leaf-pixels," << (1L << k) << ",all," << info.leafPixelHistogram[k] << '\n';
  return out.str();
}

}  // namespace

void registerModelInfo(CLI::App& app) {
  struct Options {
    std::string model, json, csv;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("model-info", "What a model's forest uses: node functions by channel, radius, kind and depth");
  cmd->footer(
      "Prints, for the split nodes of every tree, how many chose a node function of each feature group (kind and\n"
      "selection radius), channel (texture L/a/b, shape curvature/I1/I2/I3, FPFH f1/f2/f3 or chi-squared) and\n"
      "function (value, abs, sum, difference, ...), each also per depth, and how many leaves end at each depth.\n"
      "With each table the information gain those splits bring (bits per tree: each split's gain times its share of\n"
      "the tree's training pixels), and the leaves by the training pixels that reached them; models trained before\n"
      "2026-12-24 did not keep either, and show counts only.\n"
      "--json FILE writes the tables and every split node (tree, node, depth, function, threshold) for scripts;\n"
      "--csv FILE the tables in long form (table,key,depth,count; depth \"all\" for a row's total).\n"
      "Example: tofcli model-info cups.tofforest --json cups-info.json --csv cups-info.csv");
  cmd->add_option("model", o->model, "Model file (.tofforest)")->required();
  cmd->add_option("--json", o->json, "Also write the tables and split nodes as JSON to FILE")->type_name("FILE");
  cmd->add_option("--csv", o->csv, "Also write the tables as CSV to FILE")->type_name("FILE");
  cmd->callback([o] {
    for (const std::string* out : {&o->json, &o->csv})
      if (!out->empty()) {
        if (fs::is_directory(*out)) throw tof::WriteError(*out, "is a folder; give a file name");
        checkWritable(*out);
      }
    if (fs::is_directory(o->model)) throw tof::BadInputError(o->model, "is a folder; give a model file (.tofforest)");
    const tof::forest::PixelModel m = tof::forest::readPixelModel(o->model);
    const ModelInfo info = tof::forest::modelInfo(m);
    printText(o->model, m, info);
    if (!o->json.empty()) {
      tof::serial::writeFileAtomic(o->json, jsonText(o->model, m, info));
      std::printf("\nwrote %s\n", o->json.c_str());
    }
    if (!o->csv.empty()) {
      tof::serial::writeFileAtomic(o->csv, csvText(info));
      std::printf("%swrote %s\n", o->json.empty() ? "\n" : "", o->csv.c_str());
    }
  });
}

}  // namespace tofcli

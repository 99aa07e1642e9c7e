#include "core/objects/descriptor_table.h"

#include <cstdio>
#include <set>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"

namespace tof::objects {
namespace {

/// CSV field: quoted when it holds a comma, quote or newline.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// ARFF nominal value / name: single-quoted, quotes and backslashes escaped.
std::string arffQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'' || c == '\\') q += '\\';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "'";
}

void appendNumber(std::string& out, float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  out += buf;
}

void checkFolds(const ObjectDatabase& db, const std::vector<int>& foldOf) {
  if (!foldOf.empty() && foldOf.size() != db.entries.size())
    throw InvalidArgumentError("descriptor table: " + std::to_string(foldOf.size()) + " folds for " + std::to_string(db.entries.size()) +
                               " objects");
  db.validate("descriptor table");
}

}  // namespace

std::string descriptorTableCsv(const ObjectDatabase& db, const std::vector<int>& foldOf) {
  checkFolds(db, foldOf);
  std::string out;
  for (const std::string& c : db.columnNames()) out += csvField(c) + ",";
  out += "instance,view,fold,class\n";
  for (size_t r = 0; r < db.entries.size(); ++r) {
    const ObjectEntry& e = db.entries[r];
    for (const auto& part : e.parts)
      for (float v : part) appendNumber(out, v), out += ',';
    out += csvField(e.instance) + "," + csvField(e.view) + "," + std::to_string(foldOf.empty() ? 0 : foldOf[r]) + "," +
           csvField(db.classes[static_cast<size_t>(e.classIndex)]) + "\n";
  }
  return out;
}

std::string descriptorTableArff(const ObjectDatabase& db, const std::vector<int>& foldOf, const std::string& relation) {
  checkFolds(db, foldOf);
  std::string out = "% ToF Workbench object descriptors (docs/experiments/objects.md, \"Descriptors\" and \"Classifiers\").\n";
  out += "% Kinds:";
  for (DescriptorKind k : db.kinds) out += " " + descriptorName(k);
  out += "\n% Remove the attributes 'instance' and 'fold' before training; 'fold' is the cross-validation fold by instance\n";
  out += "% (the same as in the CSV export). The class is the last attribute.\n";
  out += "@relation " + arffQuote(relation) + "\n\n";
  for (const std::string& c : db.columnNames()) out += "@attribute " + arffQuote(c) + " numeric\n";
  std::set<std::string> instances;
  for (const auto& e : db.entries) instances.insert(e.instance);
  out += "@attribute instance {";
  bool first = true;
  for (const auto& i : instances) out += (first ? "" : ",") + arffQuote(i), first = false;
  out += "}\n@attribute fold numeric\n@attribute class {";
  for (size_t c = 0; c < db.classes.size(); ++c) out += (c ? "," : "") + arffQuote(db.classes[c]);
  out += "}\n\n@data\n";
  for (size_t r = 0; r < db.entries.size(); ++r) {
    const ObjectEntry& e = db.entries[r];
    for (const auto& part : e.parts)
      for (float v : part) appendNumber(out, v), out += ',';
    out += arffQuote(e.instance) + "," + std::to_string(foldOf.empty() ? 0 : foldOf[r]) + "," +
           arffQuote(db.classes[static_cast<size_t>(e.classIndex)]) + "\n";
  }
  return out;
}

void writeDescriptorCsv(const ObjectDatabase& db, const std::string& path, const std::vector<int>& foldOf) {
  serial::writeFileAtomic(path, descriptorTableCsv(db, foldOf));
}

void writeDescriptorArff(const ObjectDatabase& db, const std::string& path, const std::vector<int>& foldOf) {
  serial::writeFileAtomic(path, descriptorTableArff(db, foldOf));
}

}  // namespace tof::objects

#include "core/labels/class_table.h"

#include <algorithm>
#include <cmath>

#include "core/error/errors.h"
#include "core/serial/utf8.h"

namespace tof::labels {

Rgb distinctClassColour(size_t i) {
  // Golden-angle hues: neighbours in the list look different.
  const double h = std::fmod(i * 137.508, 360.0) / 60.0, s = 0.75, v = 0.9;
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  if (h < 1) r = c, g = x;
  else if (h < 2) r = x, g = c;
  else if (h < 3) g = c, b = x;
  else if (h < 4) g = x, b = c;
  else if (h < 5) r = x, b = c;
  else r = c, b = x;
  auto u8 = [](double t) { return static_cast<std::uint8_t>(std::lround(t * 255)); };
  return {u8(r + m), u8(g + m), u8(b + m)};
}

namespace {
// Class names are stored as JSON text (project.json, classes.json, model files), which is UTF-8.
void checkNameIsUtf8(const std::string& name) {
  if (const std::string why = serial::notUtf8(name); !why.empty())
    throw InvalidArgumentError("class name '" + name + "' " + why + "; names are stored as UTF-8 (typed in a terminal of another encoding? LANG=C.UTF-8)");
}
}  // namespace

void ClassTable::add(const ClassInfo& c) {
  if (c.id == kUnlabelled) throw InvalidArgumentError("class id 0 is reserved for unlabelled pixels");
  if (c.name.empty()) throw InvalidArgumentError("a class needs a name");
  checkNameIsUtf8(c.name);
  if (find(c.id)) throw InvalidArgumentError("class id " + std::to_string(c.id) + " is used twice");
  if (idOf(c.name)) throw InvalidArgumentError("class name '" + c.name + "' is used twice");
  classes_.push_back(c);
}

std::uint16_t ClassTable::add(const std::string& name, Rgb colour) {
  std::uint16_t next = 1;
  for (const auto& c : classes_) next = std::max<std::uint16_t>(next, static_cast<std::uint16_t>(c.id + 1));
  add(ClassInfo{next, name, colour});
  return next;
}

const ClassInfo* ClassTable::find(std::uint16_t id) const {
  for (const auto& c : classes_)
    if (c.id == id) return &c;
  return nullptr;
}

std::optional<std::uint16_t> ClassTable::idOf(const std::string& name) const {
  for (const auto& c : classes_)
    if (c.name == name) return c.id;
  return std::nullopt;
}

namespace {
std::string unknown(std::uint16_t id) { return "there is no class with id " + std::to_string(id); }
}  // namespace

void ClassTable::rename(std::uint16_t id, const std::string& name) {
  auto it = std::find_if(classes_.begin(), classes_.end(), [&](const ClassInfo& c) { return c.id == id; });
  if (it == classes_.end()) throw InvalidArgumentError(unknown(id));
  if (name.empty()) throw InvalidArgumentError("a class needs a name");
  checkNameIsUtf8(name);
  const auto other = idOf(name);
  if (other && *other != id) throw InvalidArgumentError("class name '" + name + "' is used twice");
  it->name = name;
}

void ClassTable::recolour(std::uint16_t id, Rgb colour) {
  auto it = std::find_if(classes_.begin(), classes_.end(), [&](const ClassInfo& c) { return c.id == id; });
  if (it == classes_.end()) throw InvalidArgumentError(unknown(id));
  it->colour = colour;
}

void ClassTable::remove(std::uint16_t id) {
  auto it = std::find_if(classes_.begin(), classes_.end(), [&](const ClassInfo& c) { return c.id == id; });
  if (it == classes_.end()) throw InvalidArgumentError(unknown(id));
  classes_.erase(it);
}

void ClassTable::move(std::uint16_t id, size_t index) {
  auto it = std::find_if(classes_.begin(), classes_.end(), [&](const ClassInfo& c) { return c.id == id; });
  if (it == classes_.end()) throw InvalidArgumentError(unknown(id));
  const ClassInfo c = *it;
  classes_.erase(it);
  classes_.insert(classes_.begin() + static_cast<std::ptrdiff_t>(std::min(index, classes_.size())), c);
}

}  // namespace tof::labels

#pragma once
// The classes a project labels: id, name, colour. Id 0 is reserved for "unlabelled";
// background is an ordinary class with an id of its own.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tof::labels {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

struct ClassInfo {
  std::uint16_t id = 0;
  std::string name;
  Rgb colour;
  bool operator==(const ClassInfo& o) const { return id == o.id && name == o.name && colour == o.colour; }
};

/// A colour for the i-th class that differs from its neighbours' (golden-angle hue steps).
Rgb distinctClassColour(size_t index);

/// Label value meaning "no label painted here".
constexpr std::uint16_t kUnlabelled = 0;

class ClassTable {
 public:
  const std::vector<ClassInfo>& classes() const { return classes_; }
  size_t size() const { return classes_.size(); }
  bool empty() const { return classes_.empty(); }

  /// Adds a class; throws InvalidArgumentError for id 0, a duplicate id or name, or an empty name.
  void add(const ClassInfo& c);
  /// Adds a class with the next free id and returns that id.
  std::uint16_t add(const std::string& name, Rgb colour);

  const ClassInfo* find(std::uint16_t id) const;
  /// Edits; each throws InvalidArgumentError for an unknown id, an empty or duplicate name.
  void rename(std::uint16_t id, const std::string& name);
  void recolour(std::uint16_t id, Rgb colour);
  void remove(std::uint16_t id);
  /// Moves a class to position `index` (its id, and so every label, stays).
  void move(std::uint16_t id, size_t index);
  std::optional<std::uint16_t> idOf(const std::string& name) const;

  bool operator==(const ClassTable& o) const { return classes_ == o.classes_; }

 private:
  std::vector<ClassInfo> classes_;
};

}  // namespace tof::labels

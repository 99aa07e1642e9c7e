#include "core/labels/class_table_json.h"

#include <cstdio>

#include "core/error/errors.h"
#include "core/serial/json_errors.h"
#include "core/serial/json_file.h"

namespace tof::labels::detail {

nlohmann::json classTableToJson(const ClassTable& t) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : t.classes()) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", c.colour.r, c.colour.g, c.colour.b);
    a.push_back({{"id", c.id}, {"name", c.name}, {"colour", hex}});
  }
  return a;
}

ClassTable classTableFromJson(const nlohmann::json& j, const std::string& path) try {
  if (!j.is_array()) throw BadInputError(path, "\"classes\" must be an array");
  ClassTable t;
  for (const auto& c : j) {
    const int id = serial::intField(c, "id", path);
    if (id < 1 || id > 65535) throw BadInputError(path, "class id " + std::to_string(id) + " is outside 1..65535");
    const std::string colour = serial::stringField(c, "colour", path);
    unsigned r = 0, g = 0, b = 0;
    if (colour.size() != 7 || std::sscanf(colour.c_str(), "#%02x%02x%02x", &r, &g, &b) != 3)
      throw BadInputError(path, "class colour '" + colour + "' is not of the form #rrggbb");
    try {
      t.add(ClassInfo{static_cast<std::uint16_t>(id), serial::stringField(c, "name", path),
                      Rgb{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)}});
    } catch (const InvalidArgumentError& e) {
      throw BadInputError(path, e.what());
    }
  }
  return t;
} catch (const nlohmann::json::exception& e) {
  serial::throwJsonContentError(path, e);
}

}  // namespace tof::labels::detail

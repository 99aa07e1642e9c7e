#include "core/importers/uw_scene_boxes.h"

#include <cmath>

#include "core/error/errors.h"
#include "core/importers/detail/mat_v5.h"

namespace tof::importers {

std::vector<std::vector<LabelledBox>> readUwSceneBoxes(const std::string& path) {
  using importers::MatValue;
  const auto v = importers::readMatValue(path, "bboxes");
  if (!v) throw BadInputError(path, "has no variable 'bboxes' (a UW RGB-D Scenes annotation file has one)");
  if (v->kind != MatValue::Kind::Cell) throw BadInputError(path, "variable 'bboxes' is not a cell array (one cell per frame)");
  std::vector<std::vector<LabelledBox>> frames;
  for (size_t f = 0; f < v->items.size(); ++f) {
    const MatValue& s = v->items[f];
    std::vector<LabelledBox> boxes;
    if (s.kind == MatValue::Kind::Struct) {
      for (size_t e = 0; e < s.elements(); ++e) {
        auto number = [&](const char* name) {
          const MatValue* m = s.field(e, name);
          if (!m || m->kind != MatValue::Kind::Numeric || m->numbers.empty() || !std::isfinite(m->numbers[0]))
            throw BadInputError(path, "bboxes{" + std::to_string(f + 1) + "}(" + std::to_string(e + 1) + ")." + name + " is not a number");
          return static_cast<int>(std::lround(m->numbers[0]));
        };
        LabelledBox b;
        if (const MatValue* c = s.field(e, "category"); c && c->kind == MatValue::Kind::Char) b.category = c->text;
        b.instance = s.field(e, "instance") ? number("instance") : 0;
        const int top = number("top"), bottom = number("bottom"), left = number("left"), right = number("right");
        if (bottom < top || right < left)
          throw BadInputError(path, "bboxes{" + std::to_string(f + 1) + "}(" + std::to_string(e + 1) + ") is an empty box");
        b.box = cv::Rect(left - 1, top - 1, right - left + 1, bottom - top + 1);
        boxes.push_back(b);
      }
    } else if (s.kind != MatValue::Kind::Empty && s.elements() != 0) {
      throw BadInputError(path, "bboxes{" + std::to_string(f + 1) + "} is neither a struct array nor empty");
    }
    frames.push_back(std::move(boxes));
  }
  return frames;
}

}  // namespace tof::importers

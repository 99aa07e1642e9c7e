#include "widgets/views/tag_layout.h"

#include <algorithm>

namespace tof::widgets {
namespace {

QRectF intoView(QRectF r, const QRectF& view) {
  r.moveLeft(std::clamp(r.left(), view.left(), std::max(view.left(), view.right() - r.width())));
  r.moveTop(std::clamp(r.top(), view.top(), std::max(view.top(), view.bottom() - r.height())));
  return r;
}

bool clearOf(const QRectF& r, const QVector<QRectF>& placed) {
  return std::none_of(placed.begin(), placed.end(), [&](const QRectF& p) { return p.intersects(r); });
}

}  // namespace

QVector<QRectF> layoutTags(const QVector<QRectF>& shapes, const QVector<QSizeF>& sizes, const QRectF& view) {
  QVector<QRectF> placed;
  placed.reserve(shapes.size());
  for (int i = 0; i < shapes.size() && i < sizes.size(); ++i) {
    const QRectF& b = shapes[i];
    const QSizeF s = sizes[i];
    const double gap = 1;
    QRectF above(QPointF(b.left(), b.top() - s.height() - gap), s);
    if (above.top() < view.top()) above.moveTop(b.top() + gap);  // at the view's top edge: inside the shape
    const QRectF candidates[] = {
        intoView(above, view),
        intoView(QRectF(QPointF(b.right() - s.width(), b.top() - s.height() - gap), s), view),
        intoView(QRectF(QPointF(b.left(), b.bottom() + gap), s), view),
        intoView(QRectF(QPointF(b.left(), b.top() + gap), s), view),
    };
    QRectF chosen;
    for (const QRectF& c : candidates)
      if (clearOf(c, placed)) {
        chosen = c;
        break;
      }
    if (chosen.isNull()) {  // every place taken: the first one, stepped up, then down, until clear
      const QRectF first = candidates[0];
      const double step = s.height() + gap;
      for (const double dir : {-1.0, 1.0}) {
        for (QRectF c = first.translated(0, dir * step); c.top() >= view.top() && c.bottom() <= view.bottom();
             c.translate(0, dir * step))
          if (clearOf(c, placed)) {
            chosen = c;
            break;
          }
        if (!chosen.isNull()) break;
      }
      if (chosen.isNull()) chosen = first;
    }
    placed.push_back(chosen);
  }
  return placed;
}

}  // namespace tof::widgets

#pragma once
// Where the name tags of shapes drawn over an image go, so that no tag covers another (two
// objects side by side on a table, each tagged at its top left corner, put one tag over the
// other's). Plain geometry, in the view's coordinates.
#include <QRectF>
#include <QSizeF>
#include <QVector>

namespace tof::widgets {

/// Places a tag of `sizes[i]` beside each shape whose bounding box is `shapes[i]`, in order: at
/// the first of these places that is clear of the tags placed before it, each moved into `view`:
/// above the shape's top left corner (inside the shape's top when there is no room above), above
/// its top right corner, below its bottom left corner, inside its top left corner. When none is
/// clear, the first place moved up (then down) a tag's height at a time until it is; when nothing
/// in the view is clear, the first place. Returns the tags' rectangles, in the order given.
QVector<QRectF> layoutTags(const QVector<QRectF>& shapes, const QVector<QSizeF>& sizes, const QRectF& view);

}  // namespace tof::widgets

#pragma once
// A panel in a vertical scroll area: a dock (or a column of one) shorter than its panel
// scrolls instead of squeezing the panel's texts, so the window still fits a small screen.
class QScrollArea;
class QWidget;

namespace tof::widgets {

/// `panel` in a scroll area named `name`, parented to `parent`: the area keeps the panel's full
/// width and at least `minHeight` of its height (all of a shorter panel). Not for GL widgets
/// (they draw outside a scrolled viewport).
QScrollArea* scrolling(QWidget* panel, const char* name, int minHeight, QWidget* parent);

}  // namespace tof::widgets

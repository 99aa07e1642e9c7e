#include "widgets/common/flow_bar.h"

#include <QBoxLayout>
#include <QFrame>
#include <QLayout>
#include <QToolButton>

#include <algorithm>
#include <vector>

namespace tof::widgets {
namespace {

/// Left to right, wrapping to a new row where the next item would not fit; every row as high
/// as its tallest item, items centred in it. Hidden widgets take no room.
class FlowLayout : public QLayout {
 public:
  explicit FlowLayout(QWidget* parent) : QLayout(parent) { setContentsMargins(4, 2, 4, 2); }
  ~FlowLayout() override {
    while (QLayoutItem* item = takeAt(0)) delete item;
  }
  void addItem(QLayoutItem* item) override { items_.push_back(item); }
  int count() const override { return static_cast<int>(items_.size()); }
  QLayoutItem* itemAt(int i) const override { return i >= 0 && i < count() ? items_[static_cast<size_t>(i)] : nullptr; }
  QLayoutItem* takeAt(int i) override {
    if (i < 0 || i >= count()) return nullptr;
    QLayoutItem* item = items_[static_cast<size_t>(i)];
    items_.erase(items_.begin() + i);
    return item;
  }
  Qt::Orientations expandingDirections() const override { return {}; }
  bool hasHeightForWidth() const override { return true; }
  int heightForWidth(int width) const override { return arrange(QRect(0, 0, width, 0), false); }
  void setGeometry(const QRect& rect) override {
    QLayout::setGeometry(rect);
    arrange(rect, true);
  }
  QSize sizeHint() const override {
    // One row of everything: what the bar would like.
    int w = 0, h = 0;
    for (QLayoutItem* item : items_)
      if (!item->isEmpty()) w += item->sizeHint().width() + gap(), h = std::max(h, item->sizeHint().height());
    const QMargins m = contentsMargins();
    return {w + m.left() + m.right(), h + m.top() + m.bottom()};
  }
  QSize minimumSize() const override {
    // As narrow as the widest single item (the rest wraps).
    int w = 0, h = 0;
    for (QLayoutItem* item : items_)
      if (!item->isEmpty()) w = std::max(w, item->minimumSize().width()), h = std::max(h, item->sizeHint().height());
    const QMargins m = contentsMargins();
    return {w + m.left() + m.right(), h + m.top() + m.bottom()};
  }
  static int gap() { return 6; }

 private:
  /// Lays the items out in `rect` (or only measures, apply = false); returns the height used.
  int arrange(const QRect& rect, bool apply) const {
    const QMargins m = contentsMargins();
    const QRect area = rect.adjusted(m.left(), m.top(), -m.right(), -m.bottom());
    int x = area.x(), y = area.y(), rowHeight = 0;
    std::vector<std::pair<QLayoutItem*, QPoint>> row;
    auto finishRow = [&] {
      if (apply)
        for (auto& [item, at] : row) {
          const QSize s = item->sizeHint();
          item->setGeometry(QRect(QPoint(at.x(), at.y() + (rowHeight - s.height()) / 2), s));
        }
      row.clear();
    };
    for (QLayoutItem* item : items_) {
      if (item->isEmpty()) continue;
      const QSize s = item->sizeHint();
      if (x > area.x() && x + s.width() > area.right() + 1) {  // does not fit: a new row
        finishRow();
        x = area.x();
        y += rowHeight + gap() / 2;
        rowHeight = 0;
      }
      row.push_back({item, QPoint(x, y)});
      x += s.width() + gap();
      rowHeight = std::max(rowHeight, s.height());
    }
    finishRow();
    return y + rowHeight - rect.y() + m.bottom();
  }

  std::vector<QLayoutItem*> items_;
};

}  // namespace

FlowBar::FlowBar(QWidget* parent) : QWidget(parent) {
  new FlowLayout(this);
  QSizePolicy policy(QSizePolicy::Preferred, QSizePolicy::Preferred);
  policy.setHeightForWidth(true);
  setSizePolicy(policy);
}

void FlowBar::addWidget(QWidget* w) { layout()->addWidget(w); }

QWidget* FlowBar::addGroup(std::initializer_list<QWidget*> widgets) {
  auto* group = new QWidget(this);
  auto* row = new QHBoxLayout(group);
  row->setContentsMargins(0, 0, 0, 0);
  row->setSpacing(4);
  for (QWidget* w : widgets) row->addWidget(w);
  layout()->addWidget(group);
  return group;
}

void FlowBar::addAction(QAction* a) {
  auto* button = new QToolButton(this);
  button->setDefaultAction(a);
  button->setAutoRaise(true);
  button->setToolButtonStyle(Qt::ToolButtonTextOnly);
  layout()->addWidget(button);
}

void FlowBar::addSeparator() {
  auto* line = new QFrame(this);
  line->setFrameShape(QFrame::VLine);
  line->setFrameShadow(QFrame::Sunken);
  line->setFixedHeight(20);
  layout()->addWidget(line);
}

}  // namespace tof::widgets

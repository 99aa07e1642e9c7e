#include "widgets/labelling/posterior_bars.h"

#include <QPainter>
#include <algorithm>

namespace tof::widgets {
namespace {
constexpr int kRow = 16;
}

PosteriorBars::PosteriorBars(QWidget* parent) : QWidget(parent) {
  setToolTip(tr("The forest's posterior at the pixel under the cursor: one bar per class"));
  setMinimumHeight(2 * kRow);
}

void PosteriorBars::setPosterior(const std::vector<float>& probabilities, const std::vector<labels::ClassInfo>& classes) {
  if (probabilities == p_ && classes.size() == classes_.size()) return;
  p_ = probabilities;
  classes_ = classes;
  if (p_.size() != classes_.size()) p_.clear();
  updateGeometry();
  update();
}

QSize PosteriorBars::sizeHint() const { return {240, kRow * std::max<int>(2, static_cast<int>(classes_.size())) + 4}; }

void PosteriorBars::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  if (p_.empty()) {
    p.setPen(palette().placeholderText().color());
    p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, tr("Hover a pixel with a prediction to see its posterior"));
    return;
  }
  const int nameWidth = std::min(width() / 3, 110), valueWidth = 40;
  const int barLeft = nameWidth + 4, barMax = std::max(10, width() - barLeft - valueWidth - 4);
  const int rowHeight = std::max(10, std::min(kRow, (height() - 4) / static_cast<int>(p_.size())));
  for (size_t i = 0; i < p_.size(); ++i) {
    const int y = 2 + static_cast<int>(i) * rowHeight;
    const QColor c(classes_[i].colour.r, classes_[i].colour.g, classes_[i].colour.b);
    p.setPen(palette().text().color());
    p.drawText(QRect(2, y, nameWidth, rowHeight), Qt::AlignVCenter | Qt::AlignLeft,
               p.fontMetrics().elidedText(QString::fromStdString(classes_[i].name), Qt::ElideRight, nameWidth));
    const int w = static_cast<int>(std::clamp(p_[i], 0.0f, 1.0f) * barMax + 0.5f);
    p.fillRect(QRect(barLeft, y + 2, std::max(1, w), rowHeight - 4), c);
    p.drawText(QRect(barLeft + barMax + 4, y, valueWidth, rowHeight), Qt::AlignVCenter | Qt::AlignRight,
               QString::number(p_[i], 'f', 2));
  }
}

}  // namespace tof::widgets

#include "widgets/browser/frame_browser.h"

#include <QAbstractListModel>
#include <QLabel>
#include <QListView>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>

#include "core/io/recording.h"

namespace tof::widgets {

class FrameListModel : public QAbstractListModel {
 public:
  using QAbstractListModel::QAbstractListModel;

  void setRecording(const io::RecordingReader* r) {
    beginResetModel();
    reader_ = r;
    endResetModel();
  }
  int rowCount(const QModelIndex& parent = {}) const override {
    return parent.isValid() || !reader_ ? 0 : reader_->frameCount();
  }
  QVariant data(const QModelIndex& index, int role) const override {
    if (!reader_ || !index.isValid()) return {};
    const auto& e = reader_->indexEntry(index.row());
    if (role == Qt::DisplayRole) {
      const double t = (e.tofTimestampNs - reader_->indexEntry(0).tofTimestampNs) * 1e-9;
      return FrameBrowser::tr("Frame %1   %2 s").arg(index.row(), 5).arg(t, 0, 'f', 3);
    }
    if (role == Qt::ToolTipRole) {
      QString tip = FrameBrowser::tr("ToF timestamp: %1 ns").arg(e.tofTimestampNs);
      for (size_t c = 0; c < e.colourTimestampNs.size(); ++c)
        tip += "\n" + FrameBrowser::tr("Colour %1: %2 ns (%3 ms after ToF)")
                          .arg(c)
                          .arg(e.colourTimestampNs[c])
                          .arg((e.colourTimestampNs[c] - e.tofTimestampNs) * 1e-6, 0, 'f', 2);
      return tip;
    }
    return {};
  }

 private:
  const io::RecordingReader* reader_ = nullptr;
};

FrameBrowser::FrameBrowser(QWidget* parent) : QWidget(parent), model_(new FrameListModel(this)) {
  list_ = new QListView(this);
  list_->setModel(model_);
  list_->setUniformItemSizes(true);  // keeps long recordings fast to scroll
  list_->setSelectionMode(QAbstractItemView::SingleSelection);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setToolTip(tr("Scrub through the recording"));
  slider_->setEnabled(false);  // nothing to scrub until a recording of several frames is set
  label_ = new QLabel(tr("No recording"), this);
  details_ = new QLabel(this);
  details_->setObjectName("frameDetails");
  details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  details_->setWordWrap(true);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(label_);
  layout->addWidget(list_, 1);
  layout->addWidget(slider_);
  layout->addWidget(details_);
  connect(slider_, &QSlider::valueChanged, this, &FrameBrowser::setCurrentFrame);
  connect(slider_, &QSlider::sliderPressed, this, [this] { Q_EMIT scrubbingChanged(true); });
  connect(slider_, &QSlider::sliderReleased, this, [this] { Q_EMIT scrubbingChanged(false); });
  connect(list_->selectionModel(), &QItemSelectionModel::currentChanged, this,
          [this](const QModelIndex& idx) { if (idx.isValid()) setCurrentFrame(idx.row()); });
}

FrameBrowser::~FrameBrowser() = default;

bool FrameBrowser::isScrubbing() const { return slider_->isSliderDown(); }

int FrameBrowser::frameCount() const { return model_->rowCount(); }

void FrameBrowser::setRecording(const io::RecordingReader* reader) {
  current_ = -1;
  reader_ = reader;
  details_->clear();
  model_->setRecording(reader);
  const int n = frameCount();
  slider_->blockSignals(true);
  slider_->setRange(0, std::max(0, n - 1));
  slider_->setValue(0);
  slider_->blockSignals(false);
  slider_->setEnabled(n > 1);
  label_->setText(reader ? tr("%n frame(s)", nullptr, n) : tr("No recording"));
}

void FrameBrowser::setCurrentFrame(int index) {
  const int n = frameCount();
  if (n == 0) return;
  index = std::clamp(index, 0, n - 1);
  if (index == current_) return;
  current_ = index;
  slider_->blockSignals(true);
  slider_->setValue(index);
  slider_->blockSignals(false);
  const QModelIndex mi = model_->index(index);
  list_->selectionModel()->blockSignals(true);
  list_->selectionModel()->setCurrentIndex(mi, QItemSelectionModel::ClearAndSelect);
  list_->selectionModel()->blockSignals(false);
  list_->scrollTo(mi);
  // Each stream's time and how far the colour images are from the ToF exposure.
  const auto& e = reader_->indexEntry(index);
  QString text = tr("ToF %1 s").arg((e.tofTimestampNs - reader_->indexEntry(0).tofTimestampNs) * 1e-9, 0, 'f', 4);
  for (size_t c = 0; c < e.colourTimestampNs.size(); ++c)
    text += "\n" + tr("colour %1: %2 ms from ToF").arg(c).arg((e.colourTimestampNs[c] - e.tofTimestampNs) * 1e-6, 0, 'f', 2);
  details_->setText(text);
  Q_EMIT currentFrameChanged(index);
}

void FrameBrowser::next() { setCurrentFrame(current_ + 1); }
void FrameBrowser::previous() { setCurrentFrame(current_ - 1); }
void FrameBrowser::first() { setCurrentFrame(0); }
void FrameBrowser::last() { setCurrentFrame(frameCount() - 1); }

}  // namespace tof::widgets

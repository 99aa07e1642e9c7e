#include "widgets/preprocess/preprocess_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>

namespace tof::widgets {

PreprocessPanel::PreprocessPanel(QWidget* parent) : QWidget(parent) {
  auto* form = new QFormLayout(this);
  auto row = [&](QCheckBox* box, QWidget* value) {
    auto* w = new QWidget(this);
    auto* h = new QHBoxLayout(w);
    h->setContentsMargins(0, 0, 0, 0);
    h->addWidget(box);
    h->addWidget(value, 1);
    form->addRow(w);
  };
  amplitude_ = new QCheckBox(tr("Amplitude at least"), this);
  amplitude_->setObjectName("amplitudeFilter");
  amplitude_->setToolTip(tr("Drop measurements whose returned amplitude is this low: too noisy, or beyond the unambiguous range"));
  minAmplitude_ = new QDoubleSpinBox(this);
  minAmplitude_->setObjectName("minAmplitude");
  minAmplitude_->setRange(0, 65535);
  minAmplitude_->setDecimals(0);
  row(amplitude_, minAmplitude_);
  median_ = new QCheckBox(tr("Median filter"), this);
  median_->setObjectName("medianFilter");
  median_->setToolTip(tr("Median of the valid depths around each pixel, against noise before jump-edge detection"));
  medianSize_ = new QComboBox(this);
  medianSize_->addItem(tr("3 x 3"), 3);
  medianSize_->addItem(tr("5 x 5"), 5);
  row(median_, medianSize_);
  jumpEdges_ = new QCheckBox(tr("Jump edges below"), this);
  jumpEdges_->setObjectName("jumpEdgeFilter");
  jumpEdges_->setToolTip(tr("Remove points that lie almost along the line of sight of a neighbour: the mixed pixels between "
                            "a foreground and a background surface"));
  jumpAngle_ = new QDoubleSpinBox(this);
  jumpAngle_->setObjectName("jumpEdgeAngle");
  jumpAngle_->setRange(1, 45);
  jumpAngle_->setSuffix(tr(" deg"));
  row(jumpEdges_, jumpAngle_);
  show3D_ = new QCheckBox(tr("Show the preprocessed cloud in 3D"), this);
  show3D_->setChecked(false);
  show3D_->setObjectName("preprocessIn3D");
  form->addRow(show3D_);
  summary_ = new QLabel(this);
  summary_->setObjectName("preprocessSummary");
  summary_->setWordWrap(true);
  summary_->setMinimumHeight(3 * summary_->fontMetrics().lineSpacing());
  form->addRow(summary_);
  auto* legend = new QLabel(tr("<span style='color:#0040a0'>&#9632;</span> low amplitude &nbsp; "
                               "<span style='color:#ffd700'>&#9632;</span> jump edge &nbsp; "
                               "<span style='color:#ff00ff'>&#9632;</span> no depth"),
                            this);
  form->addRow(legend);
  setSettings(preprocess::PreprocessSettings{});
  for (QCheckBox* b : {amplitude_, median_, jumpEdges_, show3D_}) connect(b, &QCheckBox::toggled, this, &PreprocessPanel::settingsChanged);
  for (QDoubleSpinBox* b : {minAmplitude_, jumpAngle_}) {
    b->setKeyboardTracking(false);
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &PreprocessPanel::settingsChanged);
  }
  connect(medianSize_, qOverload<int>(&QComboBox::currentIndexChanged), this, &PreprocessPanel::settingsChanged);
}

preprocess::PreprocessSettings PreprocessPanel::settings() const {
  preprocess::PreprocessSettings s;
  s.amplitudeFilter = amplitude_->isChecked();
  s.minAmplitude = minAmplitude_->value();
  s.medianFilter = median_->isChecked();
  s.medianSize = medianSize_->currentData().toInt();
  s.jumpEdgeFilter = jumpEdges_->isChecked();
  s.jumpEdgeAngleDeg = jumpAngle_->value();
  return s;
}

void PreprocessPanel::setSettings(const preprocess::PreprocessSettings& s) {
  const QSignalBlocker b1(amplitude_), b2(minAmplitude_), b3(median_), b4(medianSize_), b5(jumpEdges_), b6(jumpAngle_);
  amplitude_->setChecked(s.amplitudeFilter);
  minAmplitude_->setValue(s.minAmplitude);
  median_->setChecked(s.medianFilter);
  medianSize_->setCurrentIndex(medianSize_->findData(s.medianSize));
  jumpEdges_->setChecked(s.jumpEdgeFilter);
  jumpAngle_->setValue(s.jumpEdgeAngleDeg);
}

bool PreprocessPanel::showIn3D() const { return show3D_->isChecked(); }

void PreprocessPanel::setResult(const preprocess::PreprocessResult& r, int validBefore) {
  summary_->setText(tr("Of %1 valid pixels: %2 below the amplitude threshold, %3 jump edges removed.")
                        .arg(validBefore)
                        .arg(r.lowAmplitude)
                        .arg(r.jumpEdges));
}

}  // namespace tof::widgets

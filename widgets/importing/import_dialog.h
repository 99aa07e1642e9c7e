#pragma once
// File > Import Recording: pick a folder (or a PCD file), see what was detected (format,
// frames, intrinsics and where they came from, notes such as unmatched frames) and the first
// frame before anything is written, then import with progress and cancel.
#include <QDialog>
#include <memory>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;

namespace tof::importers {
struct ImportPlan;
struct ImportOptions;
struct DepthConvention;
}  // namespace tof::importers

namespace tof::widgets {

class TaskRunner;

class ImportDialog : public QDialog {
  Q_OBJECT

 public:
  /// `defaultTargetFolder`: where new recordings go (the project's recordings folder, or empty:
  /// beside the source). `canAddToProject`: offer "add to the open project".
  ImportDialog(const QString& defaultTargetFolder, bool canAddToProject, QWidget* parent = nullptr);
  ~ImportDialog() override;

  /// Sets the source and inspects it (also what Browse does).
  void setSource(const QString& path);
  QString source() const;
  void setTarget(const QString& folder);
  QString target() const;
  /// The folder written by the last successful import.
  QString importedFolder() const { return imported_; }
  bool addToProject() const;
  /// What the inspection found (empty before one succeeded).
  QString planText() const;
  bool hasPlan() const { return plan_ != nullptr; }
  /// A plan for people, in the user's language (what the report shows; tofcli prints describePlan).
  static QString planSummary(const importers::ImportPlan& plan);

 public Q_SLOTS:
  void inspect();
  void startImport();

 Q_SIGNALS:
  void inspected(bool ok);
  void importFinished(bool ok);

 private:
  static QString depthCodingText(const importers::DepthConvention& convention);
  importers::ImportOptions options() const;
  void showError(const QString& message);

  QLineEdit* source_;
  QComboBox* format_;
  QLineEdit *depthPattern_, *colourPattern_, *amplitudePattern_, *confidencePattern_, *labelPattern_, *classFile_, *intrinsicsFile_, *intrinsics_;
  QDoubleSpinBox *depthScale_, *maxGapMs_, *fps_;
  QCheckBox *byIndex_, *radial_;
  QPlainTextEdit* report_;
  QLabel *depthPreview_, *colourPreview_;
  QLineEdit* target_;
  QCheckBox* addToProject_;
  QProgressBar* progress_;
  QPushButton *inspectButton_, *importButton_, *cancelButton_;
  TaskRunner* tasks_;
  std::shared_ptr<const importers::ImportPlan> plan_;
  QString defaultTarget_, imported_;
  QString inspectedKey_;  // source and options the plan was made with: leaving a field unchanged re-inspects nothing
  QString currentKey() const;
  bool targetEdited_ = false;
};

}  // namespace tof::widgets

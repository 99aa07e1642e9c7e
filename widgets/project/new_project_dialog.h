#pragma once
// File > New Project: a folder (new or empty), a name, and the classes to start with (a preset
// or names typed in), with the reason shown, before anything is written, when the folder
// cannot take a project. Also offers to add the recording shown.
#include <QDialog>

#include "core/labels/class_table.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace tof::widgets {

class NewProjectDialog : public QDialog {
  Q_OBJECT

 public:
  /// `shownRecording`: the folder of the recording open now (offered for adding), or empty.
  NewProjectDialog(const QString& defaultFolder, const QString& shownRecording, QWidget* parent = nullptr);

  void setFolder(const QString& folder);
  QString folder() const;
  void setProjectName(const QString& name);
  QString projectName() const;
  /// "seed", "empty" or "names" (the names typed in).
  void setClassChoice(const QString& choice);
  void setClassNames(const QString& commaSeparated);
  /// The classes chosen; InvalidArgumentError for a bad list of names (shown by problem()).
  labels::ClassTable classes() const;
  /// Add the recording shown to the new project.
  bool addShownRecording() const;
  /// Why OK is disabled ("" when it is not).
  QString problem() const;

 private:
  void validate();

  QLineEdit* folder_;
  QLineEdit* name_;
  QComboBox* classChoice_;
  QLineEdit* classNames_;
  QCheckBox* addShown_;
  QLabel* problem_;
  QPushButton* ok_;
  bool nameEdited_ = false;
};

}  // namespace tof::widgets

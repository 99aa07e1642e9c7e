#include "widgets/project/new_project_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "core/error/errors.h"
#include "core/project/project_setup.h"

namespace tof::widgets {

NewProjectDialog::NewProjectDialog(const QString& defaultFolder, const QString& shownRecording, QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(tr("New Project"));
  setObjectName("newProjectDialog");
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  layout->addLayout(form);

  folder_ = new QLineEdit(this);
  folder_->setObjectName("projectFolder");
  folder_->setPlaceholderText(tr("A new or empty folder"));
  auto* browse = new QPushButton(tr("Browse..."), this);
  auto* folderRow = new QHBoxLayout;
  folderRow->addWidget(folder_, 1);
  folderRow->addWidget(browse);
  form->addRow(tr("Folder"), folderRow);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Folder of the new project"), folder(), QString(), nullptr,
                                                   QFileDialog::ShowDirsOnly);
    if (!f.isEmpty()) setFolder(f);
  });

  name_ = new QLineEdit(this);
  name_->setObjectName("projectName");
  form->addRow(tr("Name"), name_);
  connect(name_, &QLineEdit::textEdited, this, [this] { nameEdited_ = true; });

  classChoice_ = new QComboBox(this);
  classChoice_->setObjectName("classChoice");
  classChoice_->addItem(tr("Background and the seed's seven categories"), "seed");
  classChoice_->addItem(tr("These classes:"), "names");
  classChoice_->addItem(tr("No classes yet (add them in the Labels panel)"), "empty");
  classNames_ = new QLineEdit(this);
  classNames_->setObjectName("classNames");
  classNames_->setPlaceholderText(tr("background, cup, bowl"));
  classNames_->setText("background, object");
  form->addRow(tr("Classes"), classChoice_);
  form->addRow(QString(), classNames_);
  classChoice_->setCurrentIndex(1);

  addShown_ = new QCheckBox(this);
  addShown_->setObjectName("addShownRecording");
  addShown_->setVisible(!shownRecording.isEmpty());
  addShown_->setChecked(!shownRecording.isEmpty());
  addShown_->setText(tr("Add the recording shown (%1)").arg(QFileInfo(shownRecording).fileName()));
  addShown_->setToolTip(shownRecording);
  layout->addWidget(addShown_);

  problem_ = new QLabel(this);
  problem_->setObjectName("newProjectProblem");
  problem_->setWordWrap(true);
  problem_->setStyleSheet("color: #b00020");
  layout->addWidget(problem_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  ok_->setText(tr("Create"));
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);

  connect(folder_, &QLineEdit::textChanged, this, [this](const QString& f) {
    if (!nameEdited_) name_->setText(QFileInfo(QDir::cleanPath(f)).fileName());
    validate();
  });
  connect(name_, &QLineEdit::textChanged, this, &NewProjectDialog::validate);
  connect(classChoice_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    classNames_->setEnabled(classChoice_->currentData().toString() == "names");
    validate();
  });
  connect(classNames_, &QLineEdit::textChanged, this, &NewProjectDialog::validate);
  setFolder(defaultFolder);
  setMinimumWidth(560);
}

void NewProjectDialog::setFolder(const QString& folder) { folder_->setText(QDir::cleanPath(folder)); }
QString NewProjectDialog::folder() const { return folder_->text().trimmed(); }
void NewProjectDialog::setProjectName(const QString& name) {
  nameEdited_ = true;
  name_->setText(name);
}
QString NewProjectDialog::projectName() const { return name_->text().trimmed(); }
void NewProjectDialog::setClassChoice(const QString& choice) {
  const int i = classChoice_->findData(choice);
  if (i >= 0) classChoice_->setCurrentIndex(i);
}
void NewProjectDialog::setClassNames(const QString& names) { classNames_->setText(names); }
bool NewProjectDialog::addShownRecording() const { return !addShown_->isHidden() && addShown_->isChecked(); }
QString NewProjectDialog::problem() const { return problem_->text(); }

labels::ClassTable NewProjectDialog::classes() const {
  const QString choice = classChoice_->currentData().toString();
  if (choice != "names") return project::classPreset(choice.toStdString());
  std::vector<std::string> names;
  for (const QString& n : classNames_->text().split(',')) names.push_back(n.toStdString());
  return project::classesFromNames(names);
}

void NewProjectDialog::validate() {
  QString why = QString::fromStdString(project::whyNoNewProject(folder().toStdString()));
  if (why.isEmpty() && projectName().isEmpty()) why = tr("Give the project a name.");
  if (why.isEmpty()) {
    try {
      (void)classes();
    } catch (const Error& e) {
      why = QString::fromStdString(e.what());
    }
  }
  problem_->setText(why);
  problem_->setVisible(!why.isEmpty());
  ok_->setEnabled(why.isEmpty());
}

}  // namespace tof::widgets

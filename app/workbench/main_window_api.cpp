// MainWindow's API: what the tests, the guide's screenshot driver and the command line drive,
// answered by the controllers and reactions (the window itself only lays out and wires, main_window.cpp).
#include "app/workbench/controllers/evaluation_tabs.h"
#include "app/workbench/controllers/frame_display.h"
#include "app/workbench/controllers/labelling_controller.h"
#include "app/workbench/controllers/project_controller.h"
#include "app/workbench/controllers/training_controller.h"
#include "app/workbench/main_window.h"
#include "app/workbench/main_window_reactions.h"
#include "app/workbench/reactions/export_reactions.h"
#include "app/workbench/reactions/file_reactions.h"
#include "app/workbench/reactions/objects_reactions.h"
#include "widgets/browser/frame_browser.h"
#include "widgets/common/task_scheduler.h"

namespace tof::workbench {

int MainWindow::currentFrame() const { return state_.shownFrame; }
int MainWindow::frameCount() const { return browser_->frameCount(); }
widgets::FrameImageView* MainWindow::imageView() const { return display_->imageView(); }
widgets::PointCloudView* MainWindow::cloudView() const { return display_->cloudView(); }
const cv::Mat& MainWindow::registeredColour() const { return display_->registeredColour(); }
bool MainWindow::colourRegistrationPending() const { return display_->registrationPending(); }
cv::Mat MainWindow::prediction() const { return state_.shownPrediction(); }
void MainWindow::setStream(Stream s, int camera) { display_->setStream(s, camera); }
void MainWindow::setCloudColouring(CloudColouring c) { display_->setCloudColouring(c); }
bool MainWindow::openPath(const QString& path) { return project_->openPath(path); }
void MainWindow::openDemo() { reactions_->file.demoReaction->run(); }
void MainWindow::openNewProjectDialog() { project_->openNewProjectDialog(); }
bool MainWindow::newProject(const QString& folder, const QString& name, const labels::ClassTable& classes, const QString& recording) {
  return project_->newProject(folder, name, classes, recording);
}
bool MainWindow::createProjectForShownRecording() { return project_->createProjectForShownRecording(); }
bool MainWindow::saveProjectAs(const QString& folder) { return project_->saveProjectAs(folder); }
bool MainWindow::addRecordingToProject(const QString& folder) { return project_->addRecordingToProject(folder); }
bool MainWindow::removeShownRecording() { return project_->removeShownRecording(); }
bool MainWindow::relocateRecording(const QString& id, const QString& folder) { return project_->relocateRecording(id, folder); }
QStringList MainWindow::recentPaths() const { return project_->recentPaths(); }
void MainWindow::openImport(const QString& source) { project_->openImport(source); }
bool MainWindow::addImportedRecording(const QString& folder, bool toProject) { return project_->addImportedRecording(folder, toProject); }
int MainWindow::applyRigToProject(const Rig& rig) { return project_->applyRigToProject(rig); }
bool MainWindow::selectRecording(int index) { return project_->selectRecording(index); }
void MainWindow::setMemoryLimitMiB(int mib) { project_->setMemoryLimitMiB(mib); }
int MainWindow::memoryLimitMiB() const { return project_->memoryLimitMiB(); }
bool MainWindow::saveScreenshot(const QString& file) { return ScreenshotReaction::save(this, file); }
void MainWindow::applyLabelEdit(int recording, const labels::LabelEdit& edit, bool undo) { labelling_->applyLabelEdit(recording, edit, undo); }
void MainWindow::setClassTable(const labels::ClassTable& classes) { labelling_->setClassTable(classes); }
bool MainWindow::addClass(const QString& name, const QColor& colour) { return labelling_->addClass(name, colour); }
bool MainWindow::renameClass(std::uint16_t id, const QString& name) { return labelling_->renameClass(id, name); }
bool MainWindow::recolourClass(std::uint16_t id, const QColor& colour) { return labelling_->recolourClass(id, colour); }
bool MainWindow::moveClass(std::uint16_t id, int index) { return labelling_->moveClass(id, index); }
bool MainWindow::mergeClass(std::uint16_t from, std::uint16_t into) { return labelling_->mergeClass(from, into); }
bool MainWindow::isEditingClasses() const { return labelling_->classEditRunning(); }
bool MainWindow::isWriting() const { return tasks_->pendingWrites() > 0; }
void MainWindow::train() { training_->train(); }
bool MainWindow::isTraining() const { return training_->isTraining(); }
int MainWindow::modelHistorySize() const { return training_->historySize(); }
bool MainWindow::restoreModel(int index) { return training_->restoreModel(index); }
bool MainWindow::exportModel(const QString& path) { return reactions_->file.exportModel->exportTo(path); }
bool MainWindow::exportFrameCloud(const QString& path) { return reactions_->file.exportCloud->exportTo(path); }
void MainWindow::exportPredictions(const QString& folder) { reactions_->file.exportPredictions->exportTo(folder); }
void MainWindow::exportLabels(const QString& folder) { reactions_->file.exportLabels->exportTo(folder); }

bool MainWindow::loadObjectModel(const QString& path) { return reactions_->objects.loadModel->loadFrom(path); }
QString MainWindow::recordingWarning() const { return project_->recordingWarning(); }
bool MainWindow::saveObjectModel(const QString& path) { return reactions_->objects.saveModel->saveTo(path); }
bool MainWindow::exportTracks(const QString& path) { return reactions_->objects.exportTracks->exportTo(path); }
widgets::EvaluationPanel* MainWindow::evaluationPanel() const { return evaluation_ ? evaluation_->panel() : nullptr; }
widgets::ModelInfoView* MainWindow::modelInfoView() const { return evaluation_ ? evaluation_->modelInfo() : nullptr; }
widgets::SweepPanel* MainWindow::sweepPanel() const { return evaluation_ ? evaluation_->sweepPanel() : nullptr; }
SweepController* MainWindow::sweep() const { return evaluation_ ? evaluation_->sweep() : nullptr; }

}  // namespace tof::workbench

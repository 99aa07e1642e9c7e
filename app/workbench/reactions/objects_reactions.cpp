#include "app/workbench/reactions/objects_reactions.h"

#include <QFileDialog>

#include "app/workbench/controllers/objects_controller.h"

namespace tof::workbench {

void LoadObjectModelReaction::onTriggered() {
  const QString f = QFileDialog::getOpenFileName(ctx_.window, tr("Load Object Model"), ctx_.objects->modelPath(),
                                                 tr("Object models (*.json);;All files (*)"));
  if (!f.isEmpty()) loadFrom(f);
}

bool LoadObjectModelReaction::loadFrom(const QString& path) { return ctx_.objects->loadModel(path); }

void SaveObjectModelReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Save Object Model"), "objects.json", tr("Object models (*.json)"));
  if (!f.isEmpty()) saveTo(f);
}

bool SaveObjectModelReaction::saveTo(const QString& path) { return ctx_.objects->saveModel(path); }

void ExportTracksReaction::onTriggered() {
  const QString f = QFileDialog::getSaveFileName(ctx_.window, tr("Export Tracks"), "tracks.csv", tr("CSV (*.csv);;JSON (*.json)"));
  if (!f.isEmpty()) exportTo(f);
}

bool ExportTracksReaction::exportTo(const QString& path) { return ctx_.objects->exportTracks(path); }

}  // namespace tof::workbench

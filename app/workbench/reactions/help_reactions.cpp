#include "app/workbench/reactions/help_reactions.h"

#include <oneapi/tbb/version.h>
#include <vtkVersion.h>

#include <Eigen/Core>
#include <QCoreApplication>
#include <QDesktopServices>
#include <QDir>
#include <QFileInfo>
#include <QMessageBox>
#include <QUrl>
#include <opencv2/core/utility.hpp>

#include "tof_build_info.h"

namespace tof::workbench {

QString AboutReaction::aboutText() {
  const QString commit = *TOF_BUILD_COMMIT_DATE ? QString("%1 (%2)").arg(TOF_BUILD_COMMIT, TOF_BUILD_COMMIT_DATE)
                                               : QString(TOF_BUILD_COMMIT);
  const QString eigen = QString("%1.%2.%3").arg(EIGEN_WORLD_VERSION).arg(EIGEN_MAJOR_VERSION).arg(EIGEN_MINOR_VERSION);
  // Library names and licence identifiers are the same in every language (SPDX names).
  const QString rows = QString(
                           "<tr><td>Qt</td><td>%1 (%2 %3)</td><td>LGPL-3.0</td></tr>"
                           "<tr><td>VTK</td><td>%4</td><td>BSD-3-Clause</td></tr>"
                           "<tr><td>PCL</td><td>%5 (%6)</td><td>BSD-3-Clause</td></tr>"
                           "<tr><td>OpenCV</td><td>%7</td><td>Apache-2.0</td></tr>"
                           "<tr><td>Eigen</td><td>%8</td><td>MPL-2.0</td></tr>"
                           "<tr><td>oneTBB</td><td>%9</td><td>Apache-2.0</td></tr>")
                           .arg(qVersion(), tr("built with"), QT_VERSION_STR, vtkVersion::GetVTKVersion(), TOF_PCL_VERSION,
                                tr("built with; tofcli's reference module"), QString::fromStdString(cv::getVersionString()),
                                eigen, TBB_runtime_version());
  return tr("<h3>ToF Workbench %1</h3>"
            "<p>Label Time-of-Flight and colour recordings, calibrate the rig and train per-pixel random forests.</p>"
            "<p>Build commit %2</p>")
             .arg(TOF_VERSION, commit) +
         // The project's licence (LICENSE; installed as share/doc/tofworkbench/copyright).
         tr("<p>Licence: %1 (share/doc/tofworkbench/copyright)</p>").arg(TOF_LICENSE) +
         QString("<table cellspacing=\"4\"><tr><th align=\"left\">%1</th><th align=\"left\">%2</th><th align=\"left\">%3</th></tr>%4</table>")
             .arg(tr("Library"), tr("Version"), tr("Licence"), rows);
}

void AboutReaction::onTriggered() { QMessageBox::about(ctx_.window, tr("About ToF Workbench"), aboutText()); }

QString UserGuideReaction::guideIndex() {
  // Installed: PREFIX/bin/tofworkbench and PREFIX/share/doc/tofworkbench/guide (cmake/TofInstall.cmake).
  const QString installed = QDir(QCoreApplication::applicationDirPath()).filePath("../share/doc/tofworkbench/guide/README.md");
  const QString source = QStringLiteral(TOF_SOURCE_DIR "/docs/guide/README.md");
  for (const QString& p : {installed, source})
    if (QFileInfo::exists(p)) return QFileInfo(p).canonicalFilePath();
  return {};
}

void UserGuideReaction::onTriggered() {
  const QString index = guideIndex();
  if (index.isEmpty()) {
    ctx_.showError(tr("User Guide"), tr("The user guide is not installed (share/doc/tofworkbench/guide)."));
    return;
  }
  if (!QDesktopServices::openUrl(QUrl::fromLocalFile(index)))
    ctx_.showError(tr("User Guide"), tr("No browser could open %1").arg(QDir::toNativeSeparators(index)));
}

}  // namespace tof::workbench

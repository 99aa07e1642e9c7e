#include "widgets/common/core_error_text.h"

#include <QCoreApplication>
#include <QRegularExpression>
#include <QStringList>
#include <vector>

namespace tof::widgets {
namespace {

// Templates as core writes them (core/error/errors.h and the throw sites named); %1, %2 are the
// variable parts. Each matches the end of a message after its "where" ("PATH: ", "frame 3: "),
// which is kept. A core message edited without this table stays in English, no worse; the
// help_reactions test throws some of them from core and checks the German.
const char* const kTemplates[] = {
    // FileNotFoundError
    QT_TRANSLATE_NOOP("tof::CoreErrors", "file not found"),  // errors.h default
    QT_TRANSLATE_NOOP("tof::CoreErrors", "recording folder not found"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "depth image not found"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "cannot open the PCD file"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "not a ToF Workbench project (no project.json)"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "not a ToF Workbench recording (no %1)"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "nothing to import here: no such file or folder"),
    // BadInputError, UnsupportedFormatError
    QT_TRANSLATE_NOOP("tof::CoreErrors", "not valid JSON (line %1)"),  // core/serial/json_file.cpp
    QT_TRANSLATE_NOOP("tof::CoreErrors", "missing field \"%1\""),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "no import format reads this folder"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "written by a newer ToF Workbench (%1 version %2; this build reads up to %3)"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "already exists (choose another folder or allow overwriting)"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "exists; allow overwriting to replace it"),
    // WriteError (core/serial/atomic_file.cpp, core/project)
    QT_TRANSLATE_NOOP("tof::CoreErrors", "cannot create folder: %1"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "cannot create file: %1"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "write failed: %1"),
    QT_TRANSLATE_NOOP("tof::CoreErrors", "rename failed: %1"),
};

struct Template {
  QRegularExpression pattern;  // ^(head)fixed(%1)fixed...$
  const char* english;
};

const std::vector<Template>& templates() {
  static const std::vector<Template> all = [] {
    std::vector<Template> t;
    static const QRegularExpression placeholder("%[1-9]");
    for (const char* english : kTemplates) {
      const QStringList fixed = QString::fromLatin1(english).split(placeholder);
      QStringList escaped;
      for (const QString& f : fixed) escaped << QRegularExpression::escape(f);
      // The head (core's "where: ") is as short as it can be, so "PATH: cannot create folder: X"
      // keeps "PATH: ": the template starts the message or follows a ": ".
      t.push_back({QRegularExpression("^(|.*?: )" + escaped.join("(.*)") + "$",
                                      QRegularExpression::DotMatchesEverythingOption),
                   english});
    }
    return t;
  }();
  return all;
}

}  // namespace

QString coreErrorText(const std::string& message) {
  const QString english = QString::fromStdString(message);
  for (const Template& t : templates()) {
    const QRegularExpressionMatch m = t.pattern.match(english);
    if (!m.hasMatch()) continue;
    const QString translated = QCoreApplication::translate("tof::CoreErrors", t.english);
    // One pass, so a path holding "%2" is not taken for a placeholder.
    switch (m.lastCapturedIndex()) {
      case 1: return m.captured(1) + translated;
      case 2: return m.captured(1) + translated.arg(m.captured(2));
      case 3: return m.captured(1) + translated.arg(m.captured(2), m.captured(3));
      default: return m.captured(1) + translated.arg(m.captured(2), m.captured(3), m.captured(4));
    }
  }
  return english;
}

}  // namespace tof::widgets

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

// Core's descriptive templates (core/error/text.h): what core/importers and core/calib say in an
// import plan or a calibration. Listed here for lupdate only (the look-up needs no table): a
// template added in core and not here stays in English; the import dialog test checks a plan
// of every kind it meets has no English left.
[[maybe_unused]] const char* const kTexts[] = {
    // import formats (core/importers/formats/*: description())
    QT_TRANSLATE_NOOP("tof::CoreTexts", "Azure Kinect frames (depth_*.png, ir_*.png, color_*.jpg) with the device's calibration.json"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "Azure Kinect recording (.mkv from k4arecorder): depth, IR and colour tracks, the factory calibration inside"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "NYU Depth v2 raw frames: Kinect disparity PGM and colour PPM, NYU toolbox calibration"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "organized PCD clouds (XYZ, XYZRGB(A), XYZI) through PCL: depth image and intrinsics from the cloud"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "SUN RGB-D frames: bit-rotated millimetre depth PNG, colour JPEG, intrinsics.txt"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "TUM RGB-D sequence: rgb.txt and depth.txt, depth PNG in 1/5000 m, pairs by nearest timestamp"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "University of Washington RGB-D Object / Scenes: *_depth.png, *.png, optional *_mask.png"),
    // where the intrinsics came from (ImportPlan::intrinsicsFrom)
    QT_TRANSLATE_NOOP("tof::CoreTexts", "University of Washington RGB-D dataset (depthtoclouds.m: f = 570.3 px, centre 319, 239)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "TUM RGB-D default for registered depth (fx = fy = 525, cx = 319.5, cy = 239.5; give an intrinsics file for the fr1/fr2/fr3 calibrations)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "NYU Depth v2 toolbox calibration (camera_params.m)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "assumed: PrimeSense defaults (fx = fy = 525 px at 640x480, centred); the source has no intrinsics (give the sensor's intrinsics)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "given by the user"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1, from %2"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1, from the recording's calibration.json attachment"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 (%2)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "YCB-Video intrinsic_matrix (%1)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "recovered from the organized cloud (least squares, %1 px RMS)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "Azure Kinect factory calibration (depth %1, colour %2)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "Azure Kinect factory calibration (depth %1)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "Open3D camera intrinsics"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "autolab perception intrinsics (_fx, _fy, _cx, _cy)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "JSON intrinsics (fx, fy, x_offset, y_offset)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "JSON intrinsics (fx, fy, cx, cy)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "PCL grabber intrinsics XML"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "3x3 camera matrix"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "ToF Workbench calibration"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "YAML intrinsics (fx, fy, cx, cy)"),
    // notes (ImportPlan::noteTexts)
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 depth image(s) have no amplitude image and are left out"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 depth image(s) have no colour image and are left out"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 depth image(s) have no label image and are left out"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 depth image(s) have no confidence image and are left out"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "matched by index: %1 files against %2 depth images; the surplus is ignored"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "the file names hold no timestamps: frames are %1 ms apart (set the frame rate to change it)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "importing the first %1 of %2 frames"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 depth frames have no colour frame close in time"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "ClearGrasp: the raw D435 depth (holes where the transparent objects are); the opaque replicas' depth, the dataset's truth, imports with --depth \"*-opaque-depth-img.exr\""),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "the calibration has no colour camera: the colour track is left out"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 depth images have no colour image within half a frame and are left out"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 colour images have no depth image near them"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "frames paired by rgbd.match; %1 ms apart (set the frame rate to change it)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "no intrinsics in the source: assuming PrimeSense defaults; give your sensor's intrinsics"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "colour is %1, depth %2, and there is no colour calibration: assuming both see the same field of view"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "label images are masks: 0 is \"background\", %1 \"%2\" (give a class file to name them otherwise)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "depth images are 32-bit float: read as metres"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "the cloud's points do not project onto their grid positions like a pinhole camera (%1 px RMS): depth and intrinsics are approximate"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 of %2 depth and %3 of %4 colour images have no partner within %5 ms and are left out"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "YCB-Video frames: depth = value / factor_depth (%1) and the camera from the %2 -meta.mat files (all agree)"),
    // why no board was found in a view (core/calib/checkerboard.cpp: BoardDetection::failureText)
    QT_TRANSLATE_NOOP("tof::CoreTexts", "empty image"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "no %1 board found (is all of it in view, and the corner count right?): %2 saw no board"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "no usable %1 board: %2"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1; otherwise %2 saw no board"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 found corners, but %2"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "OpenCV's sector-based and classic detectors at %1"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "OpenCV's classic detector at %1"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1, with and without local contrast equalisation (CLAHE)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "the sector-based detector at %1"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "the sector-based detector at %1 after CLAHE"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "the classic detector at %1"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "the classic detector at %1 after CLAHE"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "they do not lie on a regular grid"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "a corner is off the line of its neighbours (glare, a saturated speck or something in front of the board)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "they do not enclose alternately black and white squares (does the board have %1 inner corners?)"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "the pattern carries on beyond them: they are %1 corners inside a bigger board (count its inner corners)"),
    // lists (a, b and c)
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1, %2"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1 and %2"),
    QT_TRANSLATE_NOOP("tof::CoreTexts", "%1; %2"),
};

}  // namespace

QString coreText(const Text& text) {
  if (text.literal) return QString::fromStdString(text.id);
  const QString translated = QCoreApplication::translate("tof::CoreTexts", text.id.c_str());
  // One pass, so an argument holding "%2" is not taken for a placeholder.
  QString out;
  for (qsizetype i = 0; i < translated.size(); ++i) {
    const QChar c = translated[i];
    if (c == '%' && i + 1 < translated.size() && translated[i + 1] >= '1' && translated[i + 1] <= '9') {
      const auto k = static_cast<size_t>(translated[i + 1].unicode() - '1');
      if (k < text.args.size()) {
        out += coreText(text.args[k]);
        ++i;
        continue;
      }
    }
    out += c;
  }
  return out;
}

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

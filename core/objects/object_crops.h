#pragma once
// The objects of a recording as an image dataset (issue 23 item 5): every frame segmented
// (segmentObjects), each object with a colour crop written as two PNGs in the folder of its class
// (the classifier's name for it, or `unnamedClass` without one):
//   FOLDER/<class>/<frame>_<id>.png        the colour crop (BGR as the frame's colour camera saw it)
//   FOLDER/<class>/<frame>_<id>_mask.png   its mask, the crop's size, 255 on the object
//   FOLDER/crops.csv                       one line per object: class,crop,mask,frame,id,confidence,
//                                          colour box (x,y,w,h), depth box (x,y,w,h), pixels
// <frame> is the frame index in 5 digits. The dataset is built in a sibling folder and renamed
// to FOLDER at the end (every file written atomically), so a cancelled or failed export leaves
// no FOLDER and no half-written file.
#include <map>
#include <string>

#include "core/io/recording.h"
#include "core/objects/segmentation.h"
#include "core/task/progress.h"

namespace tof::objects {

class ObjectClassifier;

struct CropsExportOptions {
  SegmentationSettings segmentation;                 ///< colourCrops is switched on whatever it says
  const ObjectClassifier* classifier = nullptr;      ///< names the class folders; null: every object is `unnamedClass`
  std::string unnamedClass = "object";
  std::string undecidedClass = "undecided";          ///< a classifier that could not decide
};

struct CropsExportSummary {
  int frames = 0;         ///< frames segmented
  int objects = 0;        ///< objects written (two PNGs each)
  int withoutColour = 0;  ///< objects found without a colour crop (no colour image, outside it): not written
  std::map<std::string, int> perClass;  ///< objects written per class folder
  std::string note;       ///< e.g. frames where nothing was found, objects without colour
};

/// A class name as a folder name: path separators, control characters and the characters Windows
/// refuses become '_', a leading '.' too; empty becomes "_".
std::string classFolderName(const std::string& className);

/// Writes the dataset. FOLDER must not exist or be an empty folder (BadInputError naming it
/// otherwise: nothing of what is there is touched). Segmentation's refusals name the recording and
/// frame. Progress per frame; cancellable between objects (CancelledError, nothing left behind).
CropsExportSummary exportObjectCrops(const io::RecordingReader& reader, const std::string& folder, const CropsExportOptions& options,
                                     const JobControl& job = {});

}  // namespace tof::objects

#pragma once
// A project's painted labels for outside tools: labels/NNNNNN.png per painted frame (palette
// PNG: value = class id, palette = class colours) and classes.json (id, name, colour). Written
// into a staging folder and renamed into place: complete or not at all.
#include <string>

#include "core/task/progress.h"

namespace tof::project {

struct Project;

/// Returns the number of frames written (frames nobody painted are left out). WriteError if
/// `folder` exists and overwrite is off or it cannot be written; BadInputError for a damaged
/// label file (naming it).
int exportLabelImages(const Project& project, const std::string& recordingId, int frameCount, int width, int height,
                      const std::string& folder, bool overwrite = false, const JobControl& job = {});

}  // namespace tof::project

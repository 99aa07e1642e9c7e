#include "core/project/project_setup.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/labels/seed_classes.h"
#include "core/serial/folder_copy.h"
#include "core/serial/utf8.h"
#include "core/serial/staging_folder.h"

namespace fs = std::filesystem;

namespace tof::project {
namespace {

bool hasId(const std::vector<ProjectRecording>& list, const std::string& id) {
  return std::any_of(list.begin(), list.end(), [&](const ProjectRecording& r) { return r.id == id; });
}

/// The folder as an absolute, normalised path (symlinks resolved where the path exists), so two
/// spellings of one folder compare equal.
fs::path canonicalFolder(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

/// `inner` lies inside `outer` (or is it).
bool isInside(const fs::path& inner, const fs::path& outer) {
  const fs::path rel = inner.lexically_relative(outer);
  return !rel.empty() && *rel.begin() != "..";
}

/// The ASCII spelling of a Latin letter with a mark, U+00C0 to U+017F (Latin-1 and Latin
/// Extended-A: German, French, Nordic, Polish, Czech, Turkish, ... names), "" for the two signs
/// among them (U+00D7, U+00F7).
std::string latinLetterInAscii(char32_t code) {
  static const char* const latin1[64] = {
      "A", "A", "A", "A", "A", "A", "AE", "C", "E", "E", "E", "E", "I", "I", "I", "I",   // U+00C0
      "D", "N", "O", "O", "O", "O", "O", "",  "O", "U", "U", "U", "U", "Y", "TH", "ss",  // U+00D0
      "a", "a", "a", "a", "a", "a", "ae", "c", "e", "e", "e", "e", "i", "i", "i", "i",   // U+00E0
      "d", "n", "o", "o", "o", "o", "o", "",  "o", "u", "u", "u", "u", "y", "th", "y"};  // U+00F0
  // U+0100 to U+017F, one letter each but the ligatures (U+0132/3 IJ ij, U+0152/3 OE oe).
  static const char extendedA[] =
      "AaAaAaCcCcCcCcDdDdEeEeEeEeEeGgGgGgGgHhHhIiIiIiIiIi__JjKkkLlLlLlLlLlNnNnNnnNnOoOoOo__RrRrRrSsSsSsSsTtTtTtUuUuUuUuUuUuWwYyYZzZzZzs";
  if (code >= 0xC0 && code <= 0xFF) return latin1[code - 0xC0];
  if (code == 0x132) return "IJ";
  if (code == 0x133) return "ij";
  if (code == 0x152) return "OE";
  if (code == 0x153) return "oe";
  if (code >= 0x100 && code <= 0x17F) return std::string(1, extendedA[code - 0x100]);
  return "";
}

/// An id from a folder name: [A-Za-z0-9_.-] as they are, a Latin letter with a mark as its ASCII
/// letter ("Küche" is "Kuche"), every other character (a space, 台) one '_'; at most 56 bytes.
std::string idFromName(const std::string& name) {
  std::string id;
  for (size_t i = 0; i < name.size();) {
    const serial::CodePoint p = serial::codePointAt(name, i);
    if (p.code < 0x80) {
      const auto c = static_cast<char>(p.code);
      id += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
    } else {
      const std::string ascii = latinLetterInAscii(p.code);  // "" for a byte that is not UTF-8 (U+FFFD)
      id += ascii.empty() ? "_" : ascii;
    }
    i += p.bytes;
  }
  if (id.size() > 56) id.resize(56);
  if (!isValidRecordingId(id)) id = "recording";
  return id;
}

/// The path of a recording as the project stores it (relative inside the project). It is JSON
/// text, which is UTF-8: a folder named in another encoding (a Latin-1 name unpacked from an old
/// archive) is refused before anything is read or written.
std::string storedPath(const Project& project, const fs::path& recording) {
  const fs::path projectDir = canonicalFolder(project.folder);
  std::string stored = isInside(recording, projectDir) ? recording.lexically_relative(projectDir).string() : recording.string();
  if (const std::string why = serial::notUtf8(stored); !why.empty())
    throw InvalidArgumentError(recording.string() + ": its path " + why +
                               ", which a project cannot store; rename the folder, e.g. convmv -f latin1 -t utf8 --notest");
  return stored;
}

int countLabelFiles(const Project& p, const std::string& id) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(labelFolder(p, id), ec))
    if (e.path().extension() == ".png") ++n;
  return n;
}

std::string folderNotWritable(const fs::path& folder) {
  fs::path existing = fs::absolute(folder);
  std::error_code ec;
  while (!existing.empty() && !fs::exists(existing, ec)) existing = existing.parent_path();
  if (existing.empty() || !fs::is_directory(existing, ec)) return "its parent " + existing.string() + " is not a folder";
  if (::access(existing.c_str(), W_OK) != 0) return existing.string() + " is not writable";
  return {};
}

}  // namespace

const std::vector<ClassPresetInfo>& classPresets() {
  static const std::vector<ClassPresetInfo> presets = {
      {"seed", "background and the first seed's seven categories (cup, apple, bin, book, mouse, puncher, stapler)"},
      {"empty", "no classes yet (add them in the Labels panel)"},
  };
  return presets;
}

labels::ClassTable classPreset(const std::string& id) {
  if (id == "seed") return labels::seedClasses();
  if (id == "empty") return {};
  std::string names;
  for (const auto& p : classPresets()) names += (names.empty() ? "" : ", ") + p.id;
  throw InvalidArgumentError("no class preset '" + id + "' (there are: " + names + ")");
}

labels::ClassTable classesFromNames(const std::vector<std::string>& names) {
  labels::ClassTable t;
  for (const auto& raw : names) {
    const auto b = raw.find_first_not_of(" \t"), e = raw.find_last_not_of(" \t");
    const std::string name = b == std::string::npos ? "" : raw.substr(b, e - b + 1);
    if (name.empty()) throw InvalidArgumentError("a class name is empty (in the list of class names)");
    if (t.idOf(name)) throw InvalidArgumentError("class '" + name + "' is named twice");
    t.add(name, labels::distinctClassColour(t.size()));
  }
  return t;
}

std::string whyNoNewProject(const std::string& folder) {
  if (folder.empty()) return "no folder given";
  const fs::path f(folder);
  std::error_code ec;
  if (fs::exists(f / "project.json", ec)) return folder + " already holds a project (project.json); open it instead";
  if (fs::exists(f / io::recordingManifestName(), ec))
    return folder + " is a recording; make the project in another folder and add the recording to it";
  if (fs::exists(f, ec)) {
    if (!fs::is_directory(f, ec)) return folder + " is a file, not a folder";
    if (fs::directory_iterator(f, ec) != fs::directory_iterator())
      return folder + " is not empty; choose an empty or a new folder";
    if (ec) return folder + ": cannot be read (" + ec.message() + ")";
  }
  return folderNotWritable(f);
}

Project createProject(const std::string& folder, const std::string& name, const labels::ClassTable& classes) {
  const std::string why = whyNoNewProject(folder);
  if (!why.empty()) throw InvalidArgumentError("cannot make a project here: " + why);
  Project p;
  p.folder = folder;
  p.name = serial::asUtf8(name.empty() ? canonicalFolder(folder).filename().string() : name);  // shown, not looked up
  p.classes = classes;
  saveProject(p);
  // Where imports into the project go (the workbench's Import and `tofcli import -o
  // PROJECT/recordings/NAME`, which wants its folder to exist). The project is whole without
  // it (the workbench's import makes it too), so a folder that cannot be made is not an error.
  std::error_code ec;
  fs::create_directory(fs::path(folder) / "recordings", ec);
  return p;
}

std::string addRecording(Project& project, const std::string& recordingFolder) {
  const fs::path rec = canonicalFolder(recordingFolder);
  const std::string stored = storedPath(project, rec);  // refused first if it is not UTF-8
  const io::RecordingReader reader(rec.string());  // throws, naming the file, if it is not a recording
  for (const auto& r : project.recordings)
    if (canonicalFolder(project.recordingPath(r)) == rec)
      throw InvalidArgumentError(rec.string() + " is already in the project (as '" + r.id + "')");
  ProjectRecording added{"", stored};
  // A recording removed earlier comes back under its id, with its labels.
  const auto old = std::find_if(project.removedRecordings.begin(), project.removedRecordings.end(),
                                [&](const ProjectRecording& r) { return canonicalFolder(project.recordingPath(r)) == rec; });
  if (old != project.removedRecordings.end() && !project.findRecording(old->id)) {
    added.id = old->id;
  } else {
    // A new id: not in use, not a removed recording's, and not a label folder left on disk.
    const std::string base = idFromName(rec.filename().string());
    std::error_code ec;
    for (int n = 1; added.id.empty(); ++n) {
      const std::string id = n == 1 ? base : base + "-" + std::to_string(n);
      if (!project.findRecording(id) && !hasId(project.removedRecordings, id) && !fs::exists(labelFolder(project, id), ec))
        added.id = id;
    }
  }
  Project next = project;
  next.recordings.push_back(added);
  next.removedRecordings.erase(std::remove_if(next.removedRecordings.begin(), next.removedRecordings.end(),
                                              [&](const ProjectRecording& r) { return r.id == added.id; }),
                               next.removedRecordings.end());
  saveProject(next);
  project = next;
  return added.id;
}

void removeRecording(Project& project, const std::string& id) {
  const ProjectRecording* r = project.findRecording(id);
  if (!r) {
    std::string ids;
    for (const auto& q : project.recordings) ids += (ids.empty() ? "" : ", ") + q.id;
    throw InvalidArgumentError("the project has no recording '" + id + "'" +
                               (ids.empty() ? std::string(" (it has none)") : " (it has " + ids + ")"));
  }
  Project next = project;
  const ProjectRecording removed = *r;
  next.recordings.erase(std::remove_if(next.recordings.begin(), next.recordings.end(),
                                       [&](const ProjectRecording& q) { return q.id == id; }),
                        next.recordings.end());
  // Remembered only while labels of it are on disk.
  std::error_code ec;
  if (fs::exists(labelFolder(project, id), ec)) next.removedRecordings.push_back(removed);
  saveProject(next);
  project = next;
}

void relocateRecording(Project& project, const std::string& id, const std::string& newFolder) {
  const ProjectRecording* r = project.findRecording(id);
  if (!r) throw InvalidArgumentError("the project has no recording '" + id + "'");
  const fs::path rec = canonicalFolder(newFolder);
  const std::string stored = storedPath(project, rec);  // refused first if it is not UTF-8
  const io::RecordingReader reader(rec.string());
  for (const auto& q : project.recordings)
    if (q.id != id && canonicalFolder(project.recordingPath(q)) == rec)
      throw InvalidArgumentError(rec.string() + " is already in the project (as '" + q.id + "')");
  // The labels painted so far must fit the recording found there.
  for (int frame : paintedFrames(project, id)) {
    if (frame >= reader.frameCount())
      throw InvalidArgumentError(rec.string() + " has " + std::to_string(reader.frameCount()) + " frames, but '" + id +
                                 "' has labels on frame " + std::to_string(frame) + ": not the same recording?");
    // The label image's size is checked against the ToF grid when it is read: read each here.
    loadLabels(project, id, frame, reader.rig().tof.width(), reader.rig().tof.height());
  }
  Project next = project;
  for (auto& q : next.recordings)
    if (q.id == id) q.path = stored;
  saveProject(next);
  project = next;
}

std::vector<RecordingStatus> recordingStatus(const Project& project) {
  std::vector<RecordingStatus> out;
  for (const auto& r : project.recordings) {
    RecordingStatus s;
    s.id = r.id;
    s.path = project.recordingPath(r);
    s.labelledFrames = countLabelFiles(project, r.id);
    std::error_code ec;
    if (!fs::exists(fs::path(s.path) / io::recordingManifestName(), ec)) {
      s.problem = "no recording at " + s.path + " (moved or deleted?)";
    } else {
      try {
        const io::RecordingReader reader(s.path);
        s.found = true;
        s.frames = reader.frameCount();
        s.width = reader.rig().tof.width();
        s.height = reader.rig().tof.height();
      } catch (const Error& e) {
        s.problem = e.what();
      }
    }
    out.push_back(s);
  }
  return out;
}

Project saveProjectAs(const Project& project, const std::string& folder, const std::string& name) {
  const std::string why = whyNoNewProject(folder);
  if (!why.empty()) throw InvalidArgumentError("cannot save the project there: " + why);
  const fs::path source = canonicalFolder(project.folder), target = canonicalFolder(folder);
  if (isInside(target, source)) throw InvalidArgumentError("cannot save the project inside itself (" + folder + ")");
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw WriteError(target.parent_path().string(), "cannot create the folder: " + ec.message());
  // A staging folder of our own (it removes those that a killed save to the same folder left).
  serial::StagingFolder stagingFolder(target);
  const fs::path& staging = stagingFolder.path();
  Project copy = project;
  copy.folder = staging.string();
  copy.name = name.empty() ? project.name : serial::asUtf8(name);
  try {
    for (const char* sub : {"labels", "models"})
      if (fs::exists(source / sub)) serial::copyFolder((source / sub).string(), (staging / sub).string());
    // Recordings inside the project travel with it; the others are referred to where they are.
    for (auto* list : {&copy.recordings, &copy.removedRecordings}) {
      for (auto& r : *list) {
        const fs::path at = canonicalFolder(project.recordingPath(r));
        if (isInside(at, source)) {
          const fs::path rel = at.lexically_relative(source);
          if (fs::exists(at) && !fs::exists(staging / rel)) {
            serial::copyFolder(at.string(), (staging / rel).string());
          }
          r.path = rel.string();
        } else {
          r.path = at.string();
        }
      }
    }
    saveProject(copy);
    if (fs::exists(target)) fs::remove(target);  // empty: whyNoNewProject checked
    fs::rename(staging, target);
    stagingFolder.keep();
  } catch (const WriteError& e) {
    // A full disk: the message names the copy and the file in it, not the staging folder (which
    // goes with stagingFolder).
    std::string what = e.what();
    if (what.rfind(staging.string() + "/", 0) == 0) what.erase(0, staging.string().size() + 1);
    throw WriteError(folder, "cannot save the project there (" + what + "); nothing was written there");
  } catch (const fs::filesystem_error& e) {
    throw WriteError(folder, "cannot save the project there: " + e.code().message() +
                                 (e.path1().empty() ? std::string() : " (" + e.path1().string() + ")"));
  }
  copy.folder = folder;
  return copy;
}

}  // namespace tof::project

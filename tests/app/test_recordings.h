#pragma once
// The synthetic recordings (and the object k-NN models learnt from them) that the GUI tests open,
// by name. Rendering them is most of what a GUI test function's set-up costs (an object-views
// frame about 0.25 s of CPU, an object-mix frame 0.35 s), and every function is a process of its
// own (one CTest entry each), so the CTest fixture test_recordings (tests/app/make_test_recordings.cpp)
// renders each once per run into $TOF_TEST_RECORDINGS/<name> and the functions copy it. Without
// the fixture (a test binary run by hand) a function renders the recording itself: the same
// settings, and writeSyntheticRecording gives the same files for the same settings, so what a
// test sees does not depend on where its recording came from. No Qt here (the fixture is core only).
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "core/io/recording.h"
#include "core/objects/descriptors.h"
#include "core/objects/labelled_views.h"
#include "core/objects/object_classifier.h"
#include "core/objects/object_database.h"
#include "core/objects/object_model_file.h"
#include "core/synth/generator.h"
#include "core/synth/renderer.h"

namespace tof::test {

/// object-track recordings of the Objects learn-and-track test: two moving objects.
inline synth::SynthSettings objectTrackSettings(std::uint64_t seed, int frames) {
  synth::SynthSettings s;
  s.kind = synth::SceneKind::ObjectTrack;
  s.frames = frames;
  s.seed = seed;
  s.trackObjects = 2;
  return s;
}

constexpr int kLearnTrackLearnFrames = 8;   // recording A: each object shown over all of them
constexpr int kLearnTrackTrackFrames = 24;  // recording B, tracked from end to end

/// The first seed after `after` whose two objects are `a`'s two (category and instance) in the
/// other order: the same objects, each in the other lane, at other places and turns.
inline std::uint64_t seedWithTheSameObjectsSwapped(const synth::SynthSettings& a, std::uint64_t after) {
  const auto pa = synth::objectTrackPaths(a);
  for (std::uint64_t seed = after + 1; seed < after + 200000; ++seed) {
    const auto pb = synth::objectTrackPaths(objectTrackSettings(seed, kLearnTrackTrackFrames));
    if (pb[0].category == pa[1].category && pb[0].instance == pa[1].instance && pb[1].category == pa[0].category &&
        pb[1].instance == pa[0].instance)
      return seed;
  }
  return 0;
}

/// The synthetic rig scaled up to a 640x480 ToF camera and 1280x960 colour cameras (an Azure
/// Kinect's proportions), for frames of `s` (workbench_gui's big frames).
inline io::RecordingInfo bigRigRecordingInfo(const synth::SynthSettings& s) {
  io::RecordingInfo info = synth::synthRecordingInfo(s);
  info.rig.tof = CameraModel("tof-640", 640, 480, info.rig.colour[0].camera.intrinsics(), {});
  for (auto& c : info.rig.colour) {
    const auto& k = c.camera.intrinsics();
    c.camera = CameraModel(c.camera.name(), 1280, 960, {2 * k.fx, 2 * k.fy, 2 * k.cx, 2 * k.cy}, c.camera.distortion());
  }
  return info;
}

/// Renders the frames of `s` with bigRigRecordingInfo's rig to `folder`.
inline void writeBigRigRecording(const synth::SynthSettings& s, const std::string& folder) {
  const io::RecordingInfo info = bigRigRecordingInfo(s);
  const synth::Renderer renderer(info.rig);
  io::RecordingWriter writer(folder, info);
  for (int i = 0; i < s.frames; ++i) writer.addFrame(synth::renderFrame(renderer, s, i));
  writer.commit();
}

struct TestRecording {
  std::string name;
  synth::SynthSettings settings;
  bool knn = false;  ///< an object-views recording: the k-NN learnt from it is made beside it (<name>.objects.json)
  bool bigRig = false;  ///< rendered with bigRigRecordingInfo's rig (writeBigRigRecording)
};

/// Every named recording: what each test opened before the fixture, with the same settings.
inline std::vector<TestRecording> testRecordings() {
  auto scene = [](synth::SceneKind kind, int frames, std::uint64_t seed) {
    synth::SynthSettings s;
    s.kind = kind;
    s.frames = frames;
    s.seed = seed;
    return s;
  };
  auto mix = [&](int frames, std::uint64_t seed) { return scene(synth::SceneKind::ObjectMix, frames, seed); };
  auto views = [&](int frames, std::uint64_t seed) { return scene(synth::SceneKind::ObjectViews, frames, seed); };
  const synth::SynthSettings learn = objectTrackSettings(5, kLearnTrackLearnFrames);
  return {
      {"mix-2", mix(2, 1)},                  // project_folder_gui, label_journal_gui
      {"mix-3", mix(3, 1)},                  // workspaces
      {"mix-2-seed21", mix(2, 21)},          // objects_settings
      {"mix-4-seed21", mix(4, 21)},          // objects_workspace: the recording shown
      {"views-28-seed4", views(28, 4), true},  // objects_workspace: its model's views
      {"views-14-seed4", views(14, 4), true},  // objects_export
      {"track-16-seed8", objectTrackSettings(8, 16)},  // objects_workspace: tracked and exported
      {"big-mix-3-seed12", mix(3, 12), false, true},  // workbench_gui: 640x480 ToF, 1280x960 colour
      {"learn-track-shown", learn},  // objects_learn_track: recording A and B
      {"learn-track-again", objectTrackSettings(seedWithTheSameObjectsSwapped(learn, 100), kLearnTrackTrackFrames)},
  };
}

inline const TestRecording* findTestRecording(const std::string& name) {
  static const std::vector<TestRecording> all = testRecordings();
  for (const auto& r : all)
    if (r.name == name) return &r;
  return nullptr;
}

/// The k-NN the Objects tests name objects with: learnt from an object-views recording's truth
/// masks (7 categories) on depth histograms, Hu moments and shape measures.
inline objects::ObjectModel learnViewsKnn(const std::string& viewsFolder) {
  namespace ob = tof::objects;
  const auto labelled = ob::loadLabelledViews(viewsFolder, {});
  const std::vector<ob::DescriptorKind> kinds = {ob::DescriptorKind::HistogramOfDepth, ob::DescriptorKind::HuMoments,
                                                 ob::DescriptorKind::ShapeMeasures};
  return ob::ObjectModel{ob::ObjectClassifier::trainKnn(ob::describeObjects(labelled, kinds, {}, nullptr, 1), {}), {}};
}

inline std::string knnModelPathBeside(const std::string& folder) { return folder + ".objects.json"; }

/// Renders recording `r` to `folder` (and its k-NN beside it): what the fixture does for each.
inline void renderTestRecording(const TestRecording& r, const std::string& folder) {
  if (r.bigRig)
    writeBigRigRecording(r.settings, folder);
  else
    synth::writeSyntheticRecording(r.settings, folder);
  if (r.knn) objects::writeObjectModel(learnViewsKnn(folder), knnModelPathBeside(folder));
}

/// The fixture's folder of recordings ($TOF_TEST_RECORDINGS), empty when the run has none.
inline std::string testRecordingsFolder() {
  const char* env = std::getenv("TOF_TEST_RECORDINGS");
  return env ? std::string(env) : std::string();
}

/// Writes the named recording to `folder` (which must not exist), and for an object-views one
/// its k-NN to knnModelPathBeside(folder): copied from the fixture when the run made it, else
/// rendered and learnt here. Throws (std::invalid_argument) for a name not in testRecordings().
inline void writeTestRecording(const std::string& name, const std::string& folder) {
  namespace fs = std::filesystem;
  const TestRecording* r = findTestRecording(name);
  if (!r) throw std::invalid_argument("no test recording named \"" + name + "\" (tests/app/test_recordings.h)");
  const std::string made = testRecordingsFolder();
  const fs::path from = made.empty() ? fs::path() : fs::path(made) / name;
  std::error_code ec;
  if (!made.empty() && fs::is_directory(from, ec) && (!r->knn || fs::exists(knnModelPathBeside(from.string()), ec))) {
    fs::copy(from, folder, fs::copy_options::recursive, ec);
    if (!ec && r->knn) fs::copy_file(knnModelPathBeside(from.string()), knnModelPathBeside(folder), ec);
    if (!ec) return;
    fs::remove_all(folder);  // a half copy: render it instead
    fs::remove(knnModelPathBeside(folder));
  }
  renderTestRecording(*r, folder);
}

}  // namespace tof::test

// Bad manifests a user (or a tool, or a hand edit) can hand the program that the other bad-input
// suites did not try (issue 21 item 6's survey): each is refused with a message naming the file
// and what is wrong, and nothing on disk changes.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error/errors.h"
#include "core/io/recording.h"
#include "core/project/project.h"
#include "core/project/project_setup.h"
#include "core/synth/generator.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

class ManifestBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    synth::SynthSettings s;
    s.frames = 2;
    synth::writeSyntheticRecording(s, dir_.str("rec"));
    project::Project p = project::createProject(dir_.str("proj"), "p", project::classPreset("seed"));
    project::addRecording(p, dir_.str("rec"));
  }
  /// Edits a JSON file in place.
  template <typename F>
  void edit(const std::string& relative, F f) {
    const fs::path path = dir_.path() / relative;
    nlohmann::json j = nlohmann::json::parse(test::fileBytes(path));
    f(j);
    std::ofstream(path, std::ios::trunc) << j.dump(2);
  }
  /// Runs `f`, expects a tof::Error holding every needle, and no file changed.
  template <typename F>
  void expectRefused(F f, std::initializer_list<std::string> needles) {
    std::map<std::string, std::string> before;
    for (const auto& file : test::listFiles(dir_.path())) before[file] = test::fileBytes(dir_.path() / file);
    try {
      f();
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << "message: " << e.what();
    }
    std::map<std::string, std::string> after;
    for (const auto& file : test::listFiles(dir_.path())) after[file] = test::fileBytes(dir_.path() / file);
    EXPECT_EQ(before, after) << "files changed";
  }
  test::TempDir dir_;
};

// A header claiming a billion frames is refused from the manifest, before any frame is read or
// anything is allocated for them.
TEST_F(ManifestBadInput, RecordingClaimingABillionFramesIsRefusedFromItsManifest) {
  edit("rec/recording.json", [](nlohmann::json& j) { j["frame_count"] = 1000000000; });
  expectRefused([&] { io::RecordingReader r(dir_.str("rec")); },
                {"rec/recording.json", "\"frame_count\" says 1000000000 but 2 frames are listed"});
}

// A recording id is a folder name under labels/: "../x" would put label files outside the project.
TEST_F(ManifestBadInput, RecordingIdThatWouldLeaveTheProjectIsRefused) {
  for (const char* id : {"../x", "a/b", "", ".."}) {
    edit("proj/project.json", [&](nlohmann::json& j) { j["recordings"][0]["id"] = id; });
    expectRefused([&] { project::loadProject(dir_.str("proj")); }, {"proj/project.json", std::string("recording id '") + id + "' is not a valid name"});
  }
}

TEST_F(ManifestBadInput, ClassTableWithAnIdTwiceOrAColourThatIsNotOneIsRefused) {
  edit("proj/project.json", [](nlohmann::json& j) {
    j["classes"] = {{{"id", 1}, {"name", "a"}, {"colour", "#000000"}}, {{"id", 1}, {"name", "b"}, {"colour", "#ffffff"}}};
  });
  expectRefused([&] { project::loadProject(dir_.str("proj")); }, {"proj/project.json", "class id 1 is used twice"});
  edit("proj/project.json", [](nlohmann::json& j) { j["classes"] = {{{"id", 1}, {"name", "a"}, {"colour", "red-ish"}}}; });
  expectRefused([&] { project::loadProject(dir_.str("proj")); }, {"proj/project.json", "class colour 'red-ish' is not of the form #rrggbb"});
  // The same table in a recording's manifest.
  edit("rec/recording.json", [](nlohmann::json& j) { j["classes"] = {{{"id", 2}, {"name", "a"}, {"colour", "#12345"}}}; });
  expectRefused([&] { io::RecordingReader r(dir_.str("rec")); }, {"rec/recording.json", "class colour '#12345' is not of the form #rrggbb"});
}

}  // namespace
}  // namespace tof

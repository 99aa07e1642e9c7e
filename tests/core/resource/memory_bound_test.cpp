// Issue 21 item 5: a model file or recording that asks for more memory than the machine has is
// refused with a message naming the file and the sizes, before anything is allocated (not an
// out-of-memory kill). The machine's memory is physical memory or the cgroup limit
// (core/memory/memory_bound.h); tests that need a smaller machine say so with
// overrideMachineMemory.
#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "core/camera/rig.h"
#include "core/error/errors.h"
#include "core/forest/model_file.h"
#include "core/importers/detail/pcd_frames.h"
#include "core/io/indexed_png.h"
#include "core/io/recording.h"
#include "core/memory/memory_bound.h"
#include "core/objects/object_model_file.h"
#include "core/project/project.h"
#include "core/serial/json_file.h"
#include "core/synth/generator.h"
#include "tests/core/resource/resident.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace tof {
namespace {

constexpr std::uint64_t MiB = 1ULL << 20, GiB = 1ULL << 30;

struct MachineMemory {  // overrideMachineMemory for the scope
  explicit MachineMemory(std::uint64_t bytes) { memory::overrideMachineMemory(bytes); }
  ~MachineMemory() { memory::overrideMachineMemory(0); }
};

// The reader throws BadInputError naming `file` and both sizes, and the process grew by less
// than `maxGrowth` bytes meanwhile.
void expectRefused(const std::function<void()>& read, const std::string& file, std::uint64_t maxGrowth = 64 * MiB) {
  const std::size_t before = test::statusBytes("VmRSS");
  const bool reset = test::resetPeakResident();
  try {
    read();
    ADD_FAILURE() << file << " was read";
  } catch (const BadInputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file), std::string::npos) << m;
    EXPECT_NE(m.find("more than this machine's memory (" + memory::memorySizeText(memory::machineMemoryBytes()) + ")"), std::string::npos) << m;
    EXPECT_NE(m.find(" needs "), std::string::npos) << m;
    std::printf("refused: %s\n", m.c_str());
  }
  if (reset) {
    const std::size_t peak = test::statusBytes("VmHWM");
    EXPECT_LT(peak > before ? peak - before : 0, maxGrowth) << file << ": memory was allocated before refusing";
  }
}

// A file of `bytes` that takes no disk: its start written, the rest a hole.
bool sparseFile(const fs::path& p, const std::string& start, std::uint64_t bytes) {
  {
    std::ofstream out(p, std::ios::binary);
    out << start;
  }
  std::error_code ec;
  fs::resize_file(p, bytes, ec);
  return !ec && fs::file_size(p) == bytes;
}

// Each reader a user hands a file to, given a (sparse) file larger than the machine's memory:
// refused from the file's size before a byte is read into memory.
TEST(MemoryBound, FilesLargerThanTheMachinesMemoryAreRefusedUnread) {
  const std::uint64_t machine = memory::machineMemoryBytes();
  ASSERT_GT(machine, 0u);
  const std::uint64_t size = machine + GiB;
  test::TempDir dir;
  const std::string json = "{\"format\": \"tofworkbench.pixel-forest\", \"version\": 1, \"content\": [";
  struct Case {
    std::string name, start;
    std::function<void(const std::string&)> read;
  };
  const std::vector<Case> cases = {
      {"model.tofforest", json, [](const std::string& f) { (void)forest::readPixelModel(f); }},
      {"objects.tofobjects", json, [](const std::string& f) { (void)objects::readObjectModel(f); }},
      {"calibration.json", "{\"tof\": {", [](const std::string& f) { (void)readRig(f); }},
      {"labels.png", std::string("\x89PNG\r\n\x1a\n", 8), [](const std::string& f) { (void)io::readIndexedPng(f); }},
  };
  for (const Case& c : cases) {
    const fs::path p = dir.path() / c.name;
    if (!sparseFile(p, c.start, size)) GTEST_SKIP() << "no sparse files of " << memory::memorySizeText(size) << " in " << dir.str();
    expectRefused([&] { c.read(p.string()); }, p.string());
    fs::remove(p);
  }
  // A recording's manifest and a project's manifest, found in their folders.
  {
    synth::SynthSettings s;
    s.frames = 2;
    synth::writeSyntheticRecording(s, dir.str("rec"));
    const fs::path manifest = dir.path() / "rec" / io::recordingManifestName();
    ASSERT_TRUE(sparseFile(manifest, "{\"format\": \"tofworkbench.recording\", \"frames\": [", size));
    expectRefused([&] { io::RecordingReader r(dir.str("rec")); }, manifest.string());
    fs::create_directories(dir.path() / "project");
    const fs::path project = project::projectManifestPath(dir.str("project"));
    ASSERT_TRUE(sparseFile(project, "{\"format\": \"tofworkbench.project\", \"recordings\": [", size));
    expectRefused([&] { (void)project::loadProject(dir.str("project")); }, project.string());
  }
}

// A PCD cloud whose header and size promise more points than memory holds (binary data, so
// the file's size is no bound: it is as large): refused from the header.
TEST(MemoryBound, PcdCloudLargerThanMemoryIsRefusedFromItsHeader) {
  const std::uint64_t machine = memory::machineMemoryBytes();
  const long width = 65536, height = static_cast<long>(machine / 16 / 65536 / 2) + 16;  // 16-byte points
  char header[512];
  std::snprintf(header, sizeof header,
                "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH %ld\n"
                "HEIGHT %ld\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %ld\nDATA binary\n",
                width, height, width * height);
  test::TempDir dir;
  const fs::path p = dir.path() / "huge.pcd";
  const std::uint64_t points = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  if (!sparseFile(p, header, std::string(header).size() + points * 16)) GTEST_SKIP() << "no sparse files here";
  expectRefused([&] { (void)importers::loadPcdFrame(p.string()); }, p.string());
}

// A JSON document whose parsed form would not fit, though the file does: refused before
// parsing, from a count of its values. Said with a machine of 64 MiB.
TEST(MemoryBound, JsonWhoseParsedDocumentWouldNotFitIsRefusedBeforeParsing) {
  test::TempDir dir;
  const fs::path p = dir.path() / "model.tofforest";
  {
    std::ofstream out(p);
    out << "{\"format\": \"tofworkbench.pixel-forest\", \"version\": 1, \"content\": [";
    for (int i = 0; i < 1000000; ++i) out << (i ? ",[]" : "[]");  // 3 MB of text, 1 million arrays
    out << "]}";
  }
  MachineMemory small(64 * MiB);
  expectRefused([&] { (void)forest::readPixelModel(p.string()); }, p.string(), 32 * MiB);
  try {
    (void)forest::readPixelModel(p.string());
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find("parsing this 2.86 MiB JSON file needs"), std::string::npos) << e.what();
  }
}

// The estimate is an upper bound of what parsing takes: measured over documents of the shapes
// the project writes (numbers in arrays, as trees; objects with string fields, as manifests)
// and the worst shapes for it (empty arrays, empty objects).
TEST(MemoryBound, JsonParseEstimateIsAboveWhatParsingTakes) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan's allocator puts redzones around every block and keeps freed ones in quarantine, so a
  // parse takes more memory than with the allocator the estimate is for (measured: 25.1 MB parsed
  // against 23.0 MB estimated). The memory bound itself is checked under ASan by the refusals above.
  GTEST_SKIP() << "the estimate is for the normal allocator; ASan's makes every allocation larger";
#endif
  test::TempDir dir;
  std::mt19937 rng(2);
  const std::vector<std::pair<std::string, std::function<std::string(int)>>> shapes = {
      {"numbers", [&](int i) { return std::to_string(rng() % 100000) + "." + std::to_string(i % 97); }},
      {"small ints", [](int i) { return std::to_string(i % 10); }},
      {"empty arrays", [](int) { return std::string("[]"); }},
      {"empty objects", [](int) { return std::string("{}"); }},
      {"members", [](int i) { return "{\"id\": " + std::to_string(i) + ", \"name\": \"frame " + std::to_string(i) + "\"}"; }},
      {"long strings", [](int i) { return "\"" + std::string(40 + i % 20, 'a') + "\""; }},
  };
  for (const auto& [name, value] : shapes) {
    const fs::path p = dir.path() / "doc.json";
    {
      std::ofstream out(p);
      out << "[";
      for (int i = 0; i < 200000; ++i) out << (i ? "," : "") << value(i);
      out << "]";
    }
    const std::uint64_t fileBytes = fs::file_size(p);
    // What the bound says the document needs: found by lowering the machine until it refuses.
    std::uint64_t lo = fileBytes, hi = 64ULL * fileBytes + 64 * MiB;
    while (hi - lo > 131072) {
      const std::uint64_t mid = lo + (hi - lo) / 2;
      MachineMemory m(mid);
      bool refused = false;
      try {
        (void)serial::readJsonFile(p.string());
      } catch (const BadInputError&) {
        refused = true;
      }
      (refused ? lo : hi) = mid;
    }
    const std::uint64_t estimate = hi;
    malloc_trim(0);  // what the searches' parses freed goes back, so it cannot hide what this one takes
    const std::size_t before = test::statusBytes("VmRSS");
    ASSERT_TRUE(test::resetPeakResident()) << "needs /proc/self/clear_refs to measure";
    std::size_t peak = 0;
    {
      const nlohmann::json j = serial::readJsonFile(p.string());
      peak = test::statusBytes("VmHWM");
      ASSERT_EQ(j.size(), 200000u);
    }
    const std::uint64_t used = peak > before ? peak - before : 0;
    std::printf("%-14s %5.1f MiB of text: parsing took %6.1f MiB (peak resident growth), estimate %6.1f MiB (%.2f x)\n",
                name.c_str(), static_cast<double>(fileBytes) / MiB, static_cast<double>(used) / MiB,
                static_cast<double>(estimate) / MiB, static_cast<double>(estimate) / static_cast<double>(std::max<std::uint64_t>(used, 1)));
    EXPECT_GE(estimate, used) << name;
    EXPECT_LE(estimate, 4 * used + 16 * MiB) << name << ": the estimate would refuse documents that fit";
  }
}

// A recording whose calibration declares frames larger than the machine: refused on opening,
// naming the calibration and the frame's size; on a machine of the frame's size it opens.
TEST(MemoryBound, RecordingWhoseFramesWouldNotFitIsRefusedOnOpening) {
  test::TempDir dir;
  synth::SynthSettings s;
  s.frames = 2;
  synth::writeSyntheticRecording(s, dir.str("rec"));
  const io::RecordingInfo info = io::RecordingReader(dir.str("rec")).info();
  std::uint64_t bytes = static_cast<std::uint64_t>(info.rig.tof.width()) * static_cast<std::uint64_t>(info.rig.tof.height()) *
                        (4 + (info.hasAmplitude ? 2 : 0) + (info.hasConfidence ? 2 : 0) + (info.hasGroundTruth ? 2 : 0));
  for (const auto& c : info.rig.colour) bytes += 3ULL * static_cast<std::uint64_t>(c.camera.width()) * static_cast<std::uint64_t>(c.camera.height());
  {
    MachineMemory m(bytes / 2);
    expectRefused([&] { io::RecordingReader r(dir.str("rec")); }, (dir.path() / "rec" / "calibration.json").string());
  }
  MachineMemory m(bytes);
  EXPECT_NO_THROW(io::RecordingReader r(dir.str("rec")));
}

TEST(MemoryBound, MachineMemoryIsPhysicalMemoryOrTheCgroupLimit) {
  const std::uint64_t phys = static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  EXPECT_GT(memory::machineMemoryBytes(), 0u);
  EXPECT_LE(memory::machineMemoryBytes(), phys);
  std::printf("machine memory %s (physical %s)\n", memory::memorySizeText(memory::machineMemoryBytes()).c_str(), memory::memorySizeText(phys).c_str());
  EXPECT_EQ(memory::memorySizeText(3 * GiB / 2), "1.50 GiB");
  EXPECT_EQ(memory::memorySizeText(320 * MiB), "320 MiB");
  EXPECT_EQ(memory::memorySizeText(47 * MiB / 2), "23.5 MiB");
  EXPECT_EQ(memory::memorySizeText(80), "80 bytes");
}

}  // namespace
}  // namespace tof

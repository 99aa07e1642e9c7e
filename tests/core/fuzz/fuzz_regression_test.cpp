// Regression tests for what the fuzz targets (fuzz/, docs/reliability.md) found: each input that
// crashed a reader, leaked, hung or allocated above the reader's bound, now refused with a
// tof::Error naming the file. Named by fuzz target; the inputs are inline bytes (minimized).
#include <ImfBoxAttribute.h>
#include <ImfChannelList.h>
#include <ImfChromaticitiesAttribute.h>
#include <ImfDeepImageStateAttribute.h>
#include <ImfDoubleAttribute.h>
#include <ImfEnvmapAttribute.h>
#include <ImfFloatVectorAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfKeyCodeAttribute.h>
#include <ImfMatrixAttribute.h>
#include <ImfOutputFile.h>
#include <ImfPreviewImageAttribute.h>
#include <ImfRationalAttribute.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <ImfTiledOutputFile.h>
#include <ImfTimeCodeAttribute.h>
#include <ImfVecAttribute.h>
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <opencv2/core.hpp>

#include "core/error/errors.h"
#include "core/importers/detail/azure_mkv.h"
#include "core/importers/detail/file_layout.h"
#include "core/importers/detail/intrinsics_files.h"
#include "core/importers/detail/mat_v5.h"
#include "core/importers/detail/pcd_frames.h"
#include "core/importers/label_classes.h"
#include "core/camera/rig.h"
#include "core/forest/model_file.h"
#include "core/io/codecs/codecs.h"
#include "core/io/exr_depth.h"
#include "core/io/image_io.h"
#include "core/io/indexed_png.h"
#include "core/io/recording.h"
#include "core/labels/class_table_json.h"
#include "core/objects/collected_views.h"
#include "core/objects/object_model_file.h"
#include "core/project/project.h"
#include "core/serial/json_file.h"
#include "tests/support/k4a_mkv.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

std::string writeBytes(const test::TempDir& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir.str(name);
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

long peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

void put32(std::string& s, std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); }

// A level 5 .mat file with one zlib-compressed variable "factor_depth" whose matrix tag claims
// `claimed` bytes while the stream inflates to a few dozen.
std::string matClaiming(std::uint32_t claimed) {
  std::string head(128, ' ');
  const char text[] = "MATLAB 5.0 MAT-file, fuzz regression";
  std::memcpy(head.data(), text, sizeof text - 1);
  head[124] = 0x00;
  head[125] = 0x01;  // version 0x0100, little-endian
  head[126] = 'I';
  head[127] = 'M';
  std::string inner;
  put32(inner, 14);  // miMATRIX
  put32(inner, claimed);
  put32(inner, 6);  // array flags: miUINT32, 8 bytes, class double
  put32(inner, 8);
  put32(inner, 6);
  put32(inner, 0);
  put32(inner, 5);  // dimensions: miINT32, 1 x 1
  put32(inner, 8);
  put32(inner, 1);
  put32(inner, 1);
  put32(inner, 1);  // name: miINT8
  put32(inner, 12);
  inner += std::string("factor_depth") + std::string(4, '\0');
  uLongf n = compressBound(static_cast<uLong>(inner.size()));
  std::string z(n, '\0');
  compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(inner.data()), static_cast<uLong>(inner.size()));
  z.resize(n);
  std::string file = head;
  put32(file, 15);  // miCOMPRESSED
  put32(file, static_cast<std::uint32_t>(z.size()));
  file += z + std::string((8 - z.size() % 8) % 8, '\0');
  return file;
}

// fuzz_mat_v5: a 200-byte file whose compressed variable claims 255 MiB made the reader
// allocate (and zero) the 255 MiB before inflating; the output now grows with what inflates.
TEST(FuzzRegression, MatV5CompressedClaimIsRefusedWithoutAllocatingIt) {
  test::TempDir dir;
  const std::string path = writeBytes(dir, "claim-meta.mat", matClaiming(255u << 20));
  const long before = peakRssMb();
  try {
    (void)importers::readMatArrays(path, {"factor_depth"});
    FAIL() << "a variable that inflates short was read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("inflates short"), std::string::npos) << e.what();
  }
  EXPECT_LT(peakRssMb() - before, 64) << "the claimed size was allocated";
}

// fuzz_tum_list: a list of many equal timestamps (a damaged rgb.txt / depth.txt) made n^2
// candidate pairs: 100,000 lines asked for 10^10 (240 GB). Now at most 16 per entry.
TEST(FuzzRegression, TumListOfEqualTimesAssociatesInBoundedMemory) {
  test::TempDir dir;
  std::string text = "# depth maps\n";
  for (int i = 0; i < 100000; ++i) text += "1305031102.160407 depth/" + std::to_string(i) + ".png\n";
  const std::string path = writeBytes(dir, "depth.txt", text);
  const auto list = importers::readTimedList(path);
  ASSERT_EQ(list.size(), 100000u);
  const long before = peakRssMb();
  const auto pairs = importers::associateByTime(list, list, 0.02);
  EXPECT_LT(peakRssMb() - before, 256);
  ASSERT_FALSE(pairs.empty());
  std::vector<char> used(list.size(), 0);
  for (const auto& [i, j] : pairs) {
    EXPECT_EQ(used[j], 0) << "b entry " << j << " paired twice";
    used[j] = 1;
  }
  // A sensor's list: every frame pairs with its own time, as before.
  std::vector<importers::TimedFile> a, b;
  for (int i = 0; i < 300; ++i) {
    a.push_back({i / 30.0, "d" + std::to_string(i), i});
    b.push_back({i / 30.0 + 0.004, "c" + std::to_string(i), i});
  }
  const auto p = importers::associateByTime(a, b, 0.02);
  ASSERT_EQ(p.size(), 300u);
  for (size_t k = 0; k < p.size(); ++k) EXPECT_EQ(p[k], std::make_pair(k, k));
}

// Every JSON reader (fuzz_recording_manifest, _rig, _project, _pixel_model, _object_model,
// _collected_views, _class_file, _class_table, _intrinsics_file): a number beyond double's range
// made nlohmann's parser throw out_of_range (406), which no reader caught: an exception that is
// not a tof::Error and names no file. readJsonFile now refuses it as BadInputError.
TEST(FuzzRegression, JsonNumberOverflowIsBadInputInEveryReader) {
  // The fuzz_class_file input, as found.
  const std::string overflow = "{\"0\":12919640e00404}";
  test::TempDir dir;
  namespace fs = std::filesystem;
  const auto put = [&](const std::string& rel) {
    fs::create_directories((dir.path() / rel).parent_path());
    return writeBytes(dir, rel, overflow);
  };
  const struct {
    const char* target;
    std::string file;
    std::function<void()> read;
  } readers[] = {
      {"recording_manifest", put("rec/recording.json"), [&] { io::RecordingReader r(dir.str("rec")); }},
      {"rig", put("calibration.json"), [&] { (void)readRig(dir.str("calibration.json")); }},
      {"project", put("project/project.json"), [&] { (void)project::loadProject(dir.str("project")); }},
      {"pixel_model", put("model.tofforest"), [&] { (void)forest::readPixelModel(dir.str("model.tofforest")); }},
      {"object_model", put("objects.json"), [&] { (void)objects::readObjectModel(dir.str("objects.json")); }},
      {"collected_views", put("views/objects/views.json"), [&] { (void)objects::readCollectedViews(dir.str("views")); }},
      {"class_file", put("classes.json"), [&] { (void)importers::readClassFile(dir.str("classes.json")); }},
      {"class_table", put("table.json"),
       [&] { (void)labels::detail::classTableFromJson(serial::readJsonFile(dir.str("table.json")), dir.str("table.json")); }},
      {"intrinsics_file", put("camera_intrinsic.json"),
       [&] { (void)importers::readIntrinsicsFile(dir.str("camera_intrinsic.json"), 640, 480, 0, 0); }},
  };
  for (const auto& r : readers) {
    SCOPED_TRACE(r.target);
    try {
      r.read();
      ADD_FAILURE() << "read";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find(r.file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not valid JSON (number overflow"), std::string::npos) << e.what();
    }
  }
}

// fuzz_project: a field read with nlohmann's value() holding another type ("name": [...]) threw
// nlohmann's type_error (302) out of loadProject; the same in the recording manifest and the rig.
// Every JSON reader now ends in a catch that refuses it as BadInputError naming the file.
TEST(FuzzRegression, JsonFieldOfAnotherTypeIsBadInput) {
  test::TempDir dir;
  namespace fs = std::filesystem;
  fs::create_directories(dir.path() / "project");
  fs::create_directories(dir.path() / "rec");
  // The fuzz_project input, as found (its recording's path shortened).
  const std::string project = writeBytes(
      dir, "project/project.json",
      "{\n  \"classes\": [\n    {\n      \"colour\": \"#e63939\",\n      \"id\": 1,\n      \"name\": \"background\"\n    }\n  ],\n"
      "  \"format\": \"tofworkbench.project\",\n  \"name\":[\n    {\n      \"id\": \"f32\",\n      \"path\": \"f32\"\n    }\n  ],\n"
      "  \"version\": 1\n}\n");
  const std::string rig = writeBytes(dir, "rec/calibration.json", "{\"format\": \"tofworkbench.rig\", \"version\": 1, \"name\": 7}");
  const std::string manifest = writeBytes(
      dir, "rec/recording.json",
      "{\"format\": \"tofworkbench.recording\", \"version\": 1, \"name\": {\"a\": 1}, \"depth_encoding\": \"float32_tiff\"}");
  const struct {
    std::string file;
    std::function<void()> read;
  } readers[] = {
      {project, [&] { (void)project::loadProject(dir.str("project")); }},
      {rig, [&] { (void)readRig(rig); }},
      {manifest, [&] { io::RecordingReader r(dir.str("rec")); }},
  };
  for (const auto& r : readers) {
    SCOPED_TRACE(r.file);
    try {
      r.read();
      ADD_FAILURE() << "read";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find(r.file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("type must be string"), std::string::npos) << e.what();
    }
  }
}

// fuzz_label_png (and fuzz_imported_frame through readLabelImage): a PNG whose image data is
// damaged made libpng longjmp past the row pointers' vector, which leaked on every such file
// (LeakSanitizer). The found input (a 640x480 1-bit PNG) is refused naming the file.
TEST(FuzzRegression, LabelPngWithDamagedDataIsBadInput) {
  static const char found[] =
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x02\x80\x00\x00\x01\xe0"
    "\x01\x00\x00\x00\x00\x1d\xaa\xe1\x49\x00\x00\x00\x07\x74\x49\x4d\x45\x07\xda\x0c\x18\x08\x36\x0f"
    "\x38\x9c\xda\xc4\x00\x00\x01\x0a\x49\x44\x41\x54\x78\x9c\xed\xd8\xb1\x6d\x84\x30\x18\x86\x61\x4e"
    "\x14\x94\x1e\x81\x51\x18\x0d\x46\x63\x14\x46\xb8\x32\x45\x14\xe7\x00\x97\x29\xbf\x93\x9c\xe4\x79"
    "\x06\x78\x85\x04\xbf\xb1\x3d\x0c\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
    "\x00\x21\xeb\x47\xb2\x36\x6e\x43\xad\x7b\x30\x38\xd5\x97\xe4\x23\x96\x33\xf8\x19\x0c\xce\x67\xf0"
    "\x2b\x18\x5c\xce\x60\x0d\x06\xd7\x2b\xb8\x75\x1f\xdc\x73\xc1\xab\x57\x8f\x58\xef\x71\x07\x9f\xfd"
    "\x06\xc7\x74\x70\xba\x83\xb9\xd9\x2b\xe9\xe0\x9c\x0e\x2e\x6f\x0a\xe6\x96\x9b\x5f\x13\xcc\x2d\x88"
    "\x82\x82\x82\x7f\x2a\xd8\xff\xf2\xf5\x0f\x83\xb9\xbf\xde\xfa\xa6\x60\x6e\x6f\xd3\x82\x47\x3a\xb8"
    "\xc7\x82\x4b\x3a\x38\xdf\xc1\x2d\x16\x2c\xdd\xff\x07\xdb\x0e\x36\xd6\x6b\x7b\xec\xe0\x59\x6f\x0c"
    "\x8f\x72\x3b\x56\x24\xcf\xcb\xe1\xc9\x6b\xa3\xd2\x7f\xf0\x08\x06\x97\xec\x28\xb7\xe0\x16\x0c\xce"
    "\xe9\x60\x49\x07\xa7\x74\x70\xcc\xae\x0d\xf7\xec\x25\xef\x81\xae\xd9\xcb\x06\xd7\xec\xd5\xd7\xf5"
    "\x21\x46\xef\x0f\xcf\x0f\x71\x8f\x06\x4b\xf4\x1d\xbf\x4c\xd9\x57\x02\x00\x00\x00\x00\x00\x00\x00"
    "\x00\x00\x00\x00\x00\x00\x00\xc0\x8f\xbe\x01\x3d\x97\x96\xd2\x97\xde\xab\xda\x00\x00\x00\x00\x49"
    "\x45\x4e\x44\xae\x42\x60\x82";
  test::TempDir dir;
  const std::string path = writeBytes(dir, "000000.png", std::string(found, sizeof found - 1));
  try {
    (void)io::readIndexedPng(path);
    FAIL() << "read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("damaged PNG"), std::string::npos) << e.what();
  }
}

std::string pngChunk(const std::string& type, const std::string& body) {
  std::string c;
  const auto be32 = [&c](std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) c += static_cast<char>((v >> s) & 0xff);
  };
  be32(static_cast<std::uint32_t>(body.size()));
  const std::string tb = type + body;
  c += tb;
  be32(static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(tb.data()), static_cast<uInt>(tb.size()))));
  return c;
}

// fuzz_label_png's bound: a label PNG whose header claims 100,000 x 100,000 pixels (10 GB of
// indices) is refused from the header, before anything is allocated (label images are on the
// depth grid: at most 4096 a side, core/io/frame.h).
TEST(FuzzRegression, LabelPngLargerThanTheDepthGridIsRefusedFromItsHeader) {
  std::string ihdr;
  for (std::uint32_t v : {100000u, 100000u})
    for (int s = 24; s >= 0; s -= 8) ihdr += static_cast<char>((v >> s) & 0xff);
  ihdr += std::string("\x08\x03\x00\x00\x00", 5);  // 8-bit palette, no interlace
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + pngChunk("IHDR", ihdr) +
                          pngChunk("PLTE", std::string("\0\0\0\xff\0\0", 6)) +
                          pngChunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8)) + pngChunk("IEND", "");
  test::TempDir dir;
  const std::string path = writeBytes(dir, "000000.png", png);
  const long before = peakRssMb();
  try {
    (void)io::readIndexedPng(path);
    FAIL() << "read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("100000x100000 pixels is larger than the 4096"), std::string::npos) << e.what();
  }
  EXPECT_LT(peakRssMb() - before, 64);
}

// fuzz_pcd's bound: a 200-byte binary_compressed PCD whose header and block claim 4000 x 4000
// points of 64 bytes (1 GB) allocated both the points and the unpacked block before LZF found
// the data short. A block cannot unpack to more than 88 times its size: refused from the header.
TEST(FuzzRegression, PcdCompressedBlockClaimingMoreThanLzfUnpacksIsRefused) {
  std::string pcd =
      "VERSION .7\nFIELDS x y z rgb _\nSIZE 4 4 4 4 1\nTYPE F F F F U\nCOUNT 1 1 1 1 48\n"
      "WIDTH 4000\nHEIGHT 4000\nPOINTS 16000000\nDATA binary_compressed\n";
  put32(pcd, 64);                // compressed bytes
  put32(pcd, 16000000u * 64u);   // unpacked bytes, as the header needs
  pcd += std::string(64, '\x1f');
  test::TempDir dir;
  const std::string path = writeBytes(dir, "cloud.pcd", pcd);
  const long before = peakRssMb();
  try {
    (void)importers::loadPcdFrame(path);
    FAIL() << "read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot unpack to the 1024000000 bytes"), std::string::npos) << e.what();
  }
  EXPECT_LT(peakRssMb() - before, 64);
}

// fuzz_imported_frame (run 3, out-of-memory): an 869-byte OpenEXR depth image whose header has an
// attribute of an unknown type claiming 1.7 GB: OpenEXR 3.1 allocated it before reading it
// (malloc of 1,768,712,291 bytes in Imf::OpaqueAttribute::readValueFrom). The header's attribute
// sizes are now checked against the file first. The found input:
TEST(FuzzRegression, ExrHeaderAttributeLargerThanTheFileIsRefused) {
  static const char found[] =
    "\x76\x2f\x31\x01\x02\x00\x00\x00\xb1\x00\x63\x68\x61\x6e\x6e\x65\x6c\x73\x00\x63\x68\x6c\x69\x73"
    "\x74\x00\x37\x00\x00\x00\x42\x00\x01\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x01\x00\x00\x00"
    "\x47\x00\x01\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x01\x00\x00\x00\x52\x00\x01\x00\x00\x00"
    "\x00\x00\x00\x00\x01\x00\x00\x00\x01\x00\x00\x00\x00\x63\x6f\x6d\x70\x72\x65\x73\x73\x69\x6f\x6e"
    "\x00\x63\x68\x61\x6e\x6e\x65\x6c\x73\x63\x6f\x6d\x70\x72\x65\x73\x73\x69\x6f\x6e\x00\x01\x00\x00"
    "\x00\x03\x64\x61\x74\x61\x57\x69\x6e\x64\x6f\x77\x00\x62\x6f\x78\x32\x69\x00\x10\x00\x00\x00\x00"
    "\x00\x52\xfe\x09\x1e\x4e\x5e\x41\xfe\x2d\xbb\x89\x45\x39\x8d\x0b\xe1\xdf\x65\x18\x67\xef\xab\xac"
    "\xf9\x23\xf4\x8b\xd5\x1d\xfb\xbb\xf9\xa5\xcd\xfb\x41\xff\x01\x64\x2b\xe3\x12\xfc\x03\xff\xa0\xe5"
    "\x02\xff\x96\x85\xdc\xca\xb8\x04\xff\xc0\x3f\x68\xb9\xc0\xbf\x05\x31\x37\x34\x28\x79\x8a\x3b\xa7"
    "\x76\x64\xba\x69\xed\xe3\x0b\xb9\xf7\x65\x4e\xec\x59\xfc\x3b\xaa\x9b\x10\xbb\xd9\xe7\x0e\xfe\x6d"
    "\x53\x0b\xaf\x91\x8d\x5a\x75\x98\x2c\x74\xb9\x30\xe2\x86\x01\x64\x2b\xe3\x12\xfc\x03\xff\xa0\xe5"
    "\x02\xff\x96\x85\xdc\xca\xb8\x04\xff\xc0\x3f\x68\xb9\xc0\xbf\x05\x31\x37\x34\x28\x79\x8a\x3b\xa7"
    "\x76\x64\xba\x69\xed\xe3\x0b\xb9\xf7\x65\x4e\xec\x59\xfc\x3b\xaa\x9b\x10\xbb\xd9\xe7\x0e\xfe\x6d"
    "\x53\x0b\xaf\x57\x69\x6e\x64\x6f\x77\x00\x62\x6f\x78\x32\x69\x00\x10\x00\x00\x00\x00\x00\x52\xfe"
    "\x09\x1e\x4e\x5e\x41\xfe\x2d\xbb\x89\x45\x39\x8d\x0b\xe1\xdf\x65\x18\x67\xef\xab\xac\xf9\x23\xf4"
    "\x8b\xd5\x1d\xfb\xbb\xf9\xa5\xcd\xfb\x41\xff\x01\x64\x2b\xe3\x12\xfc\x03\xff\xa0\xe5\x02\xff\x96"
    "\x85\xdc\xca\xb8\x04\xff\xc0\x3f\x68\xb9\xc0\xbf\x05\x31\x37\x34\x28\x79\x8a\x3b\xa7\x76\x64\xba"
    "\x69\xed\xe3\x0b\xb9\xf7\x65\x4e\xec\x59\xfc\x3b\xaa\x9b\x10\xbb\xd9\xe7\x0e\xfe\x6d\x53\x0b\xaf"
    "\x91\x8d\x5a\x75\x98\x2c\x74\xb9\x30\xe2\x86\x01\x64\x2b\xe3\x12\xfc\x03\xff\xa0\xe5\x02\xff\x96"
    "\x85\xdc\xca\xb8\x04\xff\xc0\x3f\x68\xb9\xc0\xbf\x05\x31\x37\x34\x28\x79\x8a\x3b\xa7\x76\x64\xba"
    "\x69\xed\xe3\x0b\xb9\xf7\x65\x4e\xec\x59\xfc\x3b\xaa\x9b\x10\xbb\xd9\xe7\x0e\xfe\x6d\x53\x0b\xaf"
    "\x91\x8d\x5a\x75\x98\x2c\x74\xb9\x30\xe2\x86\x06\x25\xf8\xb7\x2c\x36\xf8\x07\xd5\x04\xfe\x1d\x28"
    "\xce\x0e\x02\xff\x96\xc5\x06\xff\xa0\x9a\xae\x91\x8d\x5a\x75\x98\x2c\x74\xb9\x30\xe2\x86\x06\x25"
    "\xf8\xb7\x2c\x36\xf8\x07\xd5\x04\xfe\x1d\x28\xce\x0e\x02\xff\x96\xc5\x06\xff\xa0\x9a\xae\x3c\xff"
    "\xc4\xa0\xdb\x1a\x91\xab\xe7\x77\xf9\xf9\xd7\x7b\x8e\xc3\xaa\xa3\xd5\xdb\x0a\xff\xa0\x0b\x15\xbb"
    "\x2f\xec\x88\xf7\xcf\x9c\xe5\x3f\xf0\xaf\xf4\x0d\xfe\x2d\x12\xf8\x07\x1d\x44\xe0\xdf\xda\x41\xc0"
    "\xbf\x15\x04\xfe\x41\x07\xd1\xfb\xca\x3f\x6d\xc6\xcf\x33\x59\x1c\x95\x69\x56\x84\x59\xcb\x58\x3b"
    "\xba\x94\xbd\x6f\x95\x7f\x0b\xef\xa5\x6f\xc1\x9f\xee\xfc\xa8\x16\xb7\x3d\x9f\xca\x4d\x36\xaf\xb1"
    "\x18\x38\x57\xa4\x8d\x97\x35\x5d\xc9\xbf\x96\x89\x20\xe8\x55\xff\x71\x73\x61\x06\xa6\xc0\xbf\x25"
    "\x5e\xda\x5c\xca\xde\xc1\x3f\x6e\x09\xfe\x6d\x53\xe0\x5f\xcd\x2b\xf8\x67\xb9\x94\xbd\x83\x7f\xdc"
    "\x12\xfc\xdb\xa6\xc0\xbf\x9a\xd7\x34\x47\x54\x9a\x0a\xc3\x40\x2d\x46\xa0\x6a\xe4\x5a\x7b\x7d\xd2"
    "\x6e\xe3\x56\x3e\x6c\x9b\x7f\x73\x96\xff\xe6\xb8\x5f\xcc\xbf\x05\xb3\x13\xfc\x6b\xd6\x61\x6e\x61"
    "\x6b\x04\xe0\x2b\xba\x33\x13\x82\xe0\x9f\x12\x68\x27\x0f\x35\x7f\x35\xdf\xe0\x5f\x66\x0b\xfe\x6d"
    "\xda\x59\x72\xf3\xb5\xb6\x41\xc1\xfa\x7b\xf3\xb9\xd9\x07\x3b\x15\x9f\x16\x86\xdd\x21\x54\x65\xb9"
    "\xcb\x18\x8f\xa2\xfb\x89\xf1\x6f\x81\xf6\x32\x31\xa7\x79\x52\x0d\xf8\xd7\xe2\x00\xfc\xcb\xba\x01"
    "\xff\xaa\xad\xc1\x3f\xf0\x2f\x11\xf8\x57\x1b\x05\xfc\x03\xff\x76\x48\xe5\x34\xf4\xde\xf3\xef\xff"
    "\x91\xbb\x0d\x91";
  test::TempDir dir;
  const std::string path = writeBytes(dir, "depth.exr", std::string(found, sizeof found - 1));
  const long before = peakRssMb();
  for (int reader = 0; reader < 2; ++reader) {
    try {
      if (reader == 0)
        (void)io::readExrSize(path);
      else
        (void)io::readExrDepth(path);
      ADD_FAILURE() << "read";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("claims 1768712291 bytes"), std::string::npos) << e.what();
    }
  }
  EXPECT_LT(peakRssMb() - before, 64);
}

// fuzz_imported_frame (run 5, out-of-memory): a 392-byte OpenEXR depth image whose "channels"
// attribute states 55 bytes while its channel list (read by OpenEXR up to its terminator) runs
// past them; OpenEXR then read the following bytes as an opaque attribute of 1.6 GB, which the
// walk by stated sizes never saw. Values are now walked as OpenEXR reads them. The found input:
TEST(FuzzRegression, ExrChannelListRunningPastItsStatedSizeIsRefused) {
  static const char found[] =
    "\x76\x2f\x31\x01\x02\x00\x00\x00\x63\x68\x61\x6e\x6e\x65\x6c\x73\x00\x63\x68\x6c\x69\x73\x74\x00"
    "\x37\x00\x00\x00\x42\x00\x01\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x01\x00\x00\x00\x47\x00"
    "\x01\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x01\x00\x00\x00\x52\x00\x01\x00\x00\x00\x46\x00"
    "\x01\x01\x00\x00\x01\x00\x01\x00\x00\xff\xdb\x00\x43\x00\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01"
    "\xa0\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01\x01\x00\x49\x01\x49\x2b\x00"
    "\x34\x00\x00\x00\x00\x01\x00\x00\x00\x01\x00\x00\x80\x00\x63\x6f\x6d\x70\x72\x65\x73\x73\x69\x6f"
    "\x6e\x00\x63\x68\x61\x6e\x6e\x65\x6c\x73\x63\x6f\x6d\x70\x72\x65\x73\x73\x69\x6f\x6e\x00\x01\x00"
    "\x00\x00\x03\x64\x61\x74\x61\x57\x6f\xc1\x9f\xee\xfc\xa8\x16\xb7\x3d\x9f\xca\x4d\x36\xaf\xb1\x18"
    "\x38\x57\xa4\x8d\x97\x35\x5d\xc9\xbf\x96\x89\x20\xe8\x55\xff\x71\x73\x61\x06\xa6\xc0\xbf\x25\x5e"
    "\xda\x5c\xca\xde\xc1\x3f\x6e\x09\xfe\x6d\x53\xe0\x5f\xcd\x2b\xf8\x67\xb9\x94\xbd\x83\x7f\xdc\x12"
    "\xfc\xdb\xa6\xc0\xbf\x9a\xd7\x35\x47\x54\x9a\x0a\xc3\x40\x2d\x46\xeb\x6a\xe4\x5a\x7b\x7d\xff\xff"
    "\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff"
    "\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xd2\x6e\xe3\x56\x3e\x6c\x9b\x7f\x73\x96\xff\xe6\xb8\x5f"
    "\xcc\xbf\x05\xb3\x13\xfc\x6b\xd6\x61\x6e\x61\x6b\x04\xe0\x2b\xba\x31\x13\x82\xe0\x9f\x12\x68\x27"
    "\x01\x01\x00\x00\x01\x0f\x35\x7f\x35\xdf\xe0\x5f\x66\x0b\xfe\x6d\xda\x59\x72\xf3\x00\xb5\xb6\x41"
    "\xc1\xfa\x7b\xf3\xb9\xd9\x0f\x3b\x15\xf0\x2f\x11\xf8\x57\x1b\x05\xfc\x03\xff\x76\x48\xe5\x34\xf4"
    "\xde\xf3\xef\xff\x91\xbb\x0d\x91";
  test::TempDir dir;
  const std::string path = writeBytes(dir, "depth.exr", std::string(found, sizeof found - 1));
  const long before = peakRssMb();
  for (int reader = 0; reader < 2; ++reader) {
    try {
      if (reader == 0)
        (void)io::readExrSize(path);
      else
        (void)io::readExrDepth(path);
      ADD_FAILURE() << "read";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("\"channels\" (chlist) states 55 bytes"), std::string::npos) << e.what();
    }
  }
  EXPECT_LT(peakRssMb() - before, 64);
}

// The walk above refuses a value whose stated size differs from what OpenEXR reads of it; files
// OpenEXR writes (every attribute type it knows, scan lines and tiles) must still be read, and the
// damaged sizes the walk checks are refused naming the attribute.
std::string writeExrWithEveryAttributeType(const test::TempDir& dir, const std::string& name, bool tiled) {
  const int w = 6, h = 4;
  Imf::Header header(w, h);
  header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
  header.insert("note", Imf::StringAttribute("depth in metres"));
  header.insert("cameras", Imf::StringVectorAttribute({"tof", "", "colour camera"}));
  header.insert("weights", Imf::FloatVectorAttribute({0.5f, 1.5f, 2.5f}));
  header.insert("frame", Imf::IntAttribute(7));
  header.insert("scale", Imf::DoubleAttribute(0.001));
  header.insert("rate", Imf::RationalAttribute(Imf::Rational(30000, 1001)));
  header.insert("keyCode", Imf::KeyCodeAttribute(Imf::KeyCode(1, 2, 3, 4, 5, 4, 64)));
  header.insert("timeCode", Imf::TimeCodeAttribute(Imf::TimeCode(1, 2, 3, 4)));
  header.insert("chromaticities", Imf::ChromaticitiesAttribute(Imf::Chromaticities()));
  header.insert("envmap", Imf::EnvmapAttribute(Imf::ENVMAP_LATLONG));
  header.insert("deepImageState", Imf::DeepImageStateAttribute(Imf::DIS_TIDY));
  header.insert("worldToCamera", Imf::M44fAttribute(Imath::M44f()));
  header.insert("intrinsics", Imf::M33dAttribute(Imath::M33d(500, 0, 320, 0, 500, 240, 0, 0, 1)));
  header.insert("origin", Imf::V3dAttribute(Imath::V3d(1, 2, 3)));
  header.insert("grid", Imf::V2iAttribute(Imath::V2i(w, h)));
  header.insert("crop", Imf::Box2fAttribute(Imath::Box2f(Imath::V2f(0, 0), Imath::V2f(1, 1))));
  Imf::PreviewImage preview(3, 2);
  header.setPreviewImage(preview);
  std::vector<float> z(w * h);
  for (int i = 0; i < w * h; ++i) z[static_cast<size_t>(i)] = 0.5f + 0.25f * static_cast<float>(i);
  Imf::FrameBuffer frame;
  frame.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), sizeof(float), sizeof(float) * w));
  const std::string path = dir.str(name);
  if (tiled) {
    header.setTileDescription(Imf::TileDescription(4, 4, Imf::ONE_LEVEL));
    Imf::TiledOutputFile f(path.c_str(), header);
    f.setFrameBuffer(frame);
    f.writeTiles(0, f.numXTiles() - 1, 0, f.numYTiles() - 1);
  } else {
    Imf::OutputFile f(path.c_str(), header);
    f.setFrameBuffer(frame);
    f.writePixels(h);
  }
  return path;
}

// The offset of the 4-byte stated size of the attribute `name` of type `type`.
size_t exrAttributeSizeAt(const std::string& bytes, const std::string& name, const std::string& type) {
  const std::string key = name + std::string(1, '\0') + type + std::string(1, '\0');
  const size_t at = bytes.find(key);
  EXPECT_NE(at, std::string::npos) << name;
  return at + key.size();
}

TEST(FuzzRegression, ExrAttributeWalkReadsWhatOpenExrWritesAndRefusesDamagedSizes) {
  test::TempDir dir;
  for (const bool tiled : {false, true}) {
    const std::string path = writeExrWithEveryAttributeType(dir, tiled ? "tiled.exr" : "scanlines.exr", tiled);
    EXPECT_EQ(io::readExrSize(path), cv::Size(6, 4));
    const io::ExrDepth depth = io::readExrDepth(path);
    ASSERT_EQ(depth.depth.size(), cv::Size(6, 4));
    EXPECT_FLOAT_EQ(depth.depth.at<float>(3, 5), 0.5f + 0.25f * 23);
  }
  std::ifstream in(dir.str("scanlines.exr"), std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  struct Damage {
    std::string name, type;
    std::int32_t statedDelta;  // added to the stated size
    size_t patchOffset;        // from the value's start, 0 for none
    std::int32_t patch;
    std::string expected;
  };
  const Damage damages[] = {
      {"frame", "int", 1, 0, 0, "\"frame\" (int) states 5 bytes, a int value has 4"},
      {"crop", "box2f", -4, 0, 0, "\"crop\" (box2f) states 12 bytes, a box2f value has 16"},
      {"channels", "chlist", -1, 0, 0, "\"channels\" (chlist) states 18 bytes, its channel list runs past them"},
      {"channels", "chlist", 4, 0, 0, "\"channels\" (chlist) states 23 bytes, its channel list ends after 19"},
      {"cameras", "stringvector", 0, 1, 0x40000000, "\"cameras\" (stringvector) states 28 bytes, one of its strings claims"},
      {"preview", "preview", 0, 1, 0x10000, "\"preview\" (preview) states 32 bytes, its preview image is 3x65536 pixels"},
      {"weights", "floatvector", -1, 0, 0, "\"weights\" (floatvector) states 11 bytes, not a whole number of floats"},
  };
  for (const Damage& d : damages) {
    std::string bad = good;
    const size_t sizeAt = exrAttributeSizeAt(bad, d.name, d.type);
    std::int32_t stated;
    std::memcpy(&stated, bad.data() + sizeAt, 4);
    stated += d.statedDelta;
    std::memcpy(bad.data() + sizeAt, &stated, 4);
    // the preview's height or a string vector's first length
    if (d.patchOffset != 0) std::memcpy(bad.data() + sizeAt + 4 + (d.type == "preview" ? 4 : 0), &d.patch, 4);
    const std::string path = writeBytes(dir, "damaged.exr", bad);
    for (int reader = 0; reader < 2; ++reader) {
      try {
        if (reader == 0)
          (void)io::readExrSize(path);
        else
          (void)io::readExrDepth(path);
        ADD_FAILURE() << d.expected << ": read";
      } catch (const BadInputError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(d.expected), std::string::npos) << e.what();
      }
    }
  }
}

// The real files: ClearGrasp's D435 depth images (written by OpenEXR through OpenCV) are read.
TEST(FuzzRegression, ExrAttributeWalkReadsClearGraspDepth) {
  std::string dirPath;
  TOF_REQUIRE_SHARED_DATA("cleargrasp_d435_exr/d435", dirPath);
  int read = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dirPath)) {
    if (entry.path().extension() != ".exr") continue;
    const io::ExrDepth depth = io::readExrDepth(entry.path().string());
    EXPECT_EQ(depth.depth.size(), io::readExrSize(entry.path().string())) << entry.path();
    EXPECT_GT(depth.depth.cols, 0);
    ++read;
  }
  EXPECT_EQ(read, 8);
}

// fuzz_imported_frame (run 4): a big-endian BigTIFF whose directory offset is near 2^64 wrapped
// readImageSize's "offset + n within the first 4 KiB" check, and std::string::substr threw
// std::out_of_range. The found input:
TEST(FuzzRegression, TiffDirectoryOffsetNearTwoToThe64IsBadInput) {
  static const char found[] =
    "\x4d\x4d\x00\x2b\x04\x08\x5c\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff"
    "\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff"
    "\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff"
    "\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff"
    "\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff"
    "\xff\xff\xf0\xe6\x4f\x00\x81\xd8\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
    "\x00\x82";
  test::TempDir dir;
  const std::string path = writeBytes(dir, "depth.tiff", std::string(found, sizeof found - 1));
  try {
    (void)io::readImageSize(path, "depth");
    FAIL() << "read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// fuzz_azure_mkv (2026-12-25, 60 s from the small k4arecorder-layout seeds, after 7,020
// executions; UBSan): a colour block whose time relative to its cluster (-500 us) is before the
// cluster's start (100 us) has no time; FFmpeg reports AV_NOPTS_VALUE (the lowest int64), and
// pairing colour with depth subtracted from it: a signed overflow. (The found 9,034-byte file
// was two seeds crossed; this is the same damage written on purpose.)
TEST(FuzzRegression, MkvPacketWithoutATimestampIsBadInput) {
  test::k4a::Recording r;
  r.depthWidth = 8, r.depthHeight = 6, r.irTrack = false;
  r.colourFourcc = "BGRA", r.colourWidth = 4, r.colourHeight = 3;
  const std::string depth = test::k4a::big16(cv::Mat(6, 8, CV_16UC1, cv::Scalar(900)));
  r.captures.push_back({100, depth, "", std::string(48, '\x40'), -500});
  r.captures.push_back({33433, depth, "", std::string(48, '\x40'), 0});
  test::TempDir dir;
  const std::string path = writeBytes(dir, "recording.mkv", test::k4a::write(r));
  try {
    (void)importers::scanAzureMkv(path);
    FAIL() << "scanned";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": its colour image number 1 has no timestamp"), std::string::npos) << e.what();
  }
  r.captures[0].colourOffsetUs = -50;  // within its cluster: read
  EXPECT_EQ(importers::scanAzureMkv(writeBytes(dir, "whole.mkv", test::k4a::write(r))).captures.at(0).colourNs, 50000);
}

// fuzz_azure_mkv (2026-12-25, the million-execution run, after 724,805 executions;
// out-of-memory): a 3.7 KB file whose colour packet is a JPEG with a header of 2.4 GB of pixels
// in a 16x12 COLOR track. The JPEG was decoded (libjpeg allocates what the header says) before its
// size was compared with the track's. Written here: the same JPEG header on a track of 16x12,
// and a track itself larger than the colour bound.
TEST(FuzzRegression, MkvJpegLargerThanItsTrackIsRefusedBeforeDecoding) {
  const std::vector<unsigned char> encoded = io::codecs::encodeJpeg(cv::Mat(12, 16, CV_8UC3, cv::Scalar(30, 60, 90)), 90);
  std::string jpeg(encoded.begin(), encoded.end());
  const size_t sof = jpeg.find("\xff\xc0");
  ASSERT_NE(sof, std::string::npos);
  for (size_t at : {sof + 5, sof + 7}) jpeg[at] = static_cast<char>(28000 >> 8), jpeg[at + 1] = static_cast<char>(28000 & 0xff);
  test::k4a::Recording r;
  r.depthWidth = 8, r.depthHeight = 6, r.irTrack = false;
  r.colourFourcc = "MJPG", r.colourWidth = 16, r.colourHeight = 12;
  r.captures.push_back({1000, test::k4a::big16(cv::Mat(6, 8, CV_16UC1, cv::Scalar(800))), "", jpeg, 0});
  test::TempDir dir;
  const std::string path = writeBytes(dir, "recording.mkv", test::k4a::write(r));
  const importers::MkvLayout l = importers::scanAzureMkv(path);
  const long before = peakRssMb();
  try {
    (void)importers::readAzureMkvCapture(path, l.captures.at(0));
    FAIL() << "decoded";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": the colour image at 0.001000 s is 28000x28000, its track says 16x12"),
              std::string::npos) << e.what();
  }
  EXPECT_LT(peakRssMb() - before, 64) << "the JPEG's claimed size was allocated";

  r.colourWidth = 9000, r.colourHeight = 9000;  // a track above the colour bound: refused when scanned
  const std::string big = writeBytes(dir, "big.mkv", test::k4a::write(r));
  try {
    (void)importers::scanAzureMkv(big);
    FAIL() << "scanned";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(big + ": the COLOR track's image is 9000x9000, larger than the colour images read"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tof

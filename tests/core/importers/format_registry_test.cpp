// The import formats' registry: one id per format, the lists people see made from it, and
// detection by evidence (a format's own file type, then folder layouts, then any depth images).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/error/errors.h"
#include "core/importers/format_registry.h"
#include "tests/core/importers/import_fixtures.h"
#include "tests/support/test_support.h"

namespace tof {
namespace {

using test_import::expectThrow;
using test_import::writeText;

TEST(ImportFormats, EachFormatHasOneIdAndTheListsComeFromTheRegistry) {
  const auto& importers = importers::formatImporters();
  const auto& formats = importers::importFormats();
  ASSERT_EQ(formats.size(), importers.size());
  std::set<std::string> ids;
  for (size_t i = 0; i < formats.size(); ++i) {
    EXPECT_EQ(formats[i].id, importers[i]->id());
    EXPECT_FALSE(formats[i].description.empty()) << formats[i].id;
    EXPECT_TRUE(ids.insert(formats[i].id).second) << formats[i].id << " twice";
    EXPECT_EQ(&importers::formatNamed(formats[i].id), importers[i]);
  }
  const std::string message = expectThrow<InvalidArgumentError>([] { importers::formatNamed("kinect9"); });
  EXPECT_NE(message.find("known: auto, tum"), std::string::npos) << message;
  for (const auto& id : ids) EXPECT_NE(message.find(id), std::string::npos) << id;
}

TEST(ImportFormats, DetectionAsksOwnFileTypesThenLayoutsInTheListsOrderThenAnyDepthImages) {
  test::TempDir dir;
  auto detected = [&](const std::string& source) { return importers::detectFormat(dir.str(source)).id(); };
  // A TUM folder that also holds a cloud: the cloud's own file type outranks TUM's lists.
  writeText(dir.str("both/rgb.txt"), "# timestamp filename\n");
  writeText(dir.str("both/depth.txt"), "# timestamp filename\n");
  writeText(dir.str("both/cloud.pcd"), "");
  EXPECT_EQ(detected("both"), "pcd");
  // Two layouts in one folder: the first in the list (azure-kinect before nyu).
  writeText(dir.str("kinect/calibration.json"), "{\"CalibrationInformation\": {}}");
  writeText(dir.str("kinect/d-1.pgm"), "");
  writeText(dir.str("kinect/r-1.ppm"), "");
  EXPECT_EQ(detected("kinect"), "azure-kinect");
  writeText(dir.str("nyu/d-1.pgm"), "");
  writeText(dir.str("nyu/r-1.ppm"), "");
  EXPECT_EQ(detected("nyu"), "nyu");
  writeText(dir.str("plain/x.txt"), "");
  EXPECT_EQ(detected("plain"), "images");
  // A single file only if a format owns its type.
  writeText(dir.str("take.mkv"), "");
  EXPECT_EQ(detected("take.mkv"), "azure-mkv");
  writeText(dir.str("frame.png"), "");
  const std::string message = expectThrow<UnsupportedFormatError>([&] { detected("frame.png"); });
  EXPECT_NE(message.find("a single file can only be imported if"), std::string::npos) << message;
}

}  // namespace
}  // namespace tof

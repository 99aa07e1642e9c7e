// JSON files and the text they hold: JSON is UTF-8, so a file asked to hold text in another
// encoding (a Latin-1 name) is not written, and the error names the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error/errors.h"
#include "core/serial/json_file.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace tof;

TEST(JsonFile, TextThatIsNotUtf8IsNotWrittenAndTheErrorNamesTheFile) {
  test::TempDir dir;
  try {
    serial::writeJsonFile(dir.str("x.json"), nlohmann::json{{"name", "M\xfcnchen"}});
    FAIL() << "written";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("x.json: not written: it would hold text that is not UTF-8"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.str("x.json")));
  serial::writeJsonFile(dir.str("y.json"), nlohmann::json{{"name", "M\xc3\xbc" "nchen"}});  // the same name in UTF-8
  EXPECT_TRUE(fs::exists(dir.str("y.json")));
}

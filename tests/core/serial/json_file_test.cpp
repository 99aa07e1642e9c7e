// JSON files and the text they hold: JSON is UTF-8, so text in another encoding (a Latin-1 name)
// is found before it is written, and a file asked to hold it is not written.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error/errors.h"
#include "core/serial/json_file.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace tof;

TEST(Utf8, InvalidSequencesAreFoundWhereTheyStart) {
  EXPECT_EQ(serial::invalidUtf8At("plain ascii"), std::string::npos);
  EXPECT_EQ(serial::invalidUtf8At("K\xc3\xbc" "che \xe5\x8f\xb0 \xf0\x9f\x93\xb7"), std::string::npos);  // ü, 台, a camera emoji
  EXPECT_EQ(serial::invalidUtf8At("M\xfcnchen"), 1u);        // Latin-1
  EXPECT_EQ(serial::invalidUtf8At("ab\xc3"), 2u);            // cut inside a sequence
  EXPECT_EQ(serial::invalidUtf8At("\xc0\xaf"), 0u);         // overlong '/'
  EXPECT_EQ(serial::invalidUtf8At("x\xed\xa0\x80"), 1u);   // a UTF-16 surrogate
  EXPECT_EQ(serial::invalidUtf8At("\xf4\x90\x80\x80"), 0u);  // past U+10FFFF
  EXPECT_EQ(serial::invalidUtf8At("a\x80"), 1u);             // a lone continuation byte
}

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

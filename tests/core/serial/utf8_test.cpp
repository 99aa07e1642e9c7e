// UTF-8 checks of the text users give (folder names, class names, class files): where a text
// stops being UTF-8, and the reason put in messages.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/error/errors.h"
#include "core/importers/label_classes.h"
#include "core/labels/class_table.h"
#include "core/serial/utf8.h"
#include "tests/support/test_support.h"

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

TEST(Utf8, TheReasonNamesTheFirstByteThatIsNot) {
  EXPECT_EQ(serial::notUtf8("Kaffeetasse"), "");
  EXPECT_EQ(serial::notUtf8("Tasse \xe2\x98\x95"), "");  // a hot beverage sign
  EXPECT_EQ(serial::notUtf8("B\xfc" "cher"), "is not UTF-8 text (byte 0xFC)");
}

// A name a file only shows (a model's sources, a recording's name and description): UTF-8 as it
// is, each byte that is not read as its Latin-1 letter.
TEST(Utf8, NamesThatAreNotUtf8AreShownAsLatin1) {
  EXPECT_EQ(serial::asUtf8("plain"), "plain");
  EXPECT_EQ(serial::asUtf8("K\xc3\xb6ln \xe5\x8f\xb0"), "K\xc3\xb6ln \xe5\x8f\xb0");  // UTF-8 kept
  EXPECT_EQ(serial::asUtf8("M\xfc" "nchen"), "M\xc3\xbc" "nchen");                      // Latin-1 ü
  EXPECT_EQ(serial::asUtf8("Quelle \xe9t\xe9"), "Quelle \xc3\xa9t\xc3\xa9");           // é before a letter
  EXPECT_EQ(serial::asUtf8("\x80\xff"), "\xc2\x80\xc3\xbf");
  EXPECT_EQ(serial::invalidUtf8At(serial::asUtf8("a\xed\xa0\x80\xc0\xaf")), std::string::npos);
}

// A class name typed in a Latin-1 terminal (tofcli project new --classes, class edits) is refused
// when it is added or renamed to, before any file holds it; UTF-8 names of any script are kept.
TEST(Utf8, ClassNamesThatAreNotUtf8AreRefusedNamingTheByte) {
  labels::ClassTable t;
  t.add("B\xc3\xbc" "cher", labels::Rgb{1, 2, 3});
  t.add("\xe6\x9c\xac", labels::Rgb{4, 5, 6});  // 本
  try {
    t.add("B\xfc" "cher", labels::Rgb{7, 8, 9});
    FAIL() << "added";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("is not UTF-8 text (byte 0xFC); names are stored as UTF-8"), std::string::npos) << e.what();
  }
  EXPECT_THROW(t.rename(1, "Caf\xe9"), InvalidArgumentError);
  EXPECT_EQ(t.size(), 2u);
  EXPECT_EQ(t.find(1)->name, "B\xc3\xbc" "cher");
}

// A dataset's class file saved in Latin-1: refused naming the file and the line.
TEST(Utf8, AClassFileInLatin1IsRefusedNamingTheLine) {
  test::TempDir dir;
  const std::string path = dir.str("classes.txt");
  std::ofstream(path) << "# value name\n0 unlabelled\n1 apple\n2 p\xea" "che\n";
  try {
    (void)importers::readClassFile(path);
    FAIL() << "read";
  } catch (const BadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4: the class name is not UTF-8 text (byte 0xEA); save the file as UTF-8"),
              std::string::npos)
        << e.what();
  }
}

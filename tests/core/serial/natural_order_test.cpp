// The natural order of names (core/serial/natural_order.h) that the importers, calibration and
// the experiments sort files by: numbers by value, letters without case, still a strict order.
#include "core/serial/natural_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace tof {
namespace {

using Names = std::vector<std::string>;

TEST(NaturalOrder, NumbersCompareByValue) {
  EXPECT_TRUE(serial::naturalLess("img2", "img10"));
  EXPECT_FALSE(serial::naturalLess("img10", "img2"));
  EXPECT_TRUE(serial::naturalLess("left2.jpg", "left10.jpg"));
  EXPECT_TRUE(serial::naturalLess("frame9_depth", "frame10_colour"));  // the number decides before the rest
  EXPECT_TRUE(serial::naturalLess("1305031102.175304", "1305031102.211214"));  // TUM's timestamps
  EXPECT_TRUE(serial::naturalLess("a/left1.jpg", "b/left0.jpg"));  // left to right: the folder first
}

TEST(NaturalOrder, LeadingZerosDoNotCountButStillOrder) {
  EXPECT_TRUE(serial::naturalLess("left09.jpg", "left10.jpg"));
  EXPECT_TRUE(serial::naturalLess("img007", "img10"));
  EXPECT_TRUE(serial::naturalLess("img0", "img00001"));
  // Equal but for leading zeros: one order, either way round but not both.
  EXPECT_NE(serial::naturalLess("left01.jpg", "left1.jpg"), serial::naturalLess("left1.jpg", "left01.jpg"));
}

TEST(NaturalOrder, CaseDoesNotDecideBeforeTheRest) {
  EXPECT_TRUE(serial::naturalLess("Left1.jpg", "left2.jpg"));
  EXPECT_TRUE(serial::naturalLess("apple_2", "Banana_1"));
  EXPECT_TRUE(serial::naturalLess("IMG2", "img10"));
  EXPECT_NE(serial::naturalLess("A1", "a1"), serial::naturalLess("a1", "A1"));
}

TEST(NaturalOrder, TheShorterFirstAndNothingBeforeItself) {
  EXPECT_TRUE(serial::naturalLess("left1", "left1.jpg"));
  EXPECT_TRUE(serial::naturalLess("", "a"));
  EXPECT_FALSE(serial::naturalLess("left1.jpg", "left1.jpg"));
  EXPECT_FALSE(serial::naturalLess("", ""));
}

TEST(NaturalOrder, SortsAFolderAsItsFilesAreNumbered) {
  Names names = {"img10.png", "IMG1.png", "img2.png", "img002.png", "img01.png", "img100.png", "img9.png", "a.png"};
  std::sort(names.begin(), names.end(), serial::naturalLess);
  EXPECT_EQ(names, (Names{"a.png", "IMG1.png", "img01.png", "img002.png", "img2.png", "img9.png", "img10.png", "img100.png"}));
}

}  // namespace
}  // namespace tof

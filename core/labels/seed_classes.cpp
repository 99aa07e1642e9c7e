#include "core/labels/seed_classes.h"

#include <string>

#include "core/error/errors.h"

namespace tof::labels {

ClassTable seedClasses(int categories) {
  if (categories < 1 || categories > kSecondSeedCategories)
    throw InvalidArgumentError("the seed data sets have 1 to " + std::to_string(kSecondSeedCategories) +
                               " categories, not " + std::to_string(categories));
  // Colours follow the first seed's figures where it names them (apple green, puncher magenta).
  static const ClassInfo kCategories[kSecondSeedCategories] = {
      {2, "cup", {230, 160, 30}},
      {3, "apple", {40, 200, 60}},
      {4, "bin", {60, 110, 230}},
      {5, "book", {220, 60, 50}},
      {6, "computer mouse", {0, 200, 200}},
      {7, "puncher", {220, 40, 220}},
      {8, "stapler", {240, 230, 60}},
      {9, "bowl", {250, 140, 160}},
      {10, "bottle", {120, 80, 200}},
      {11, "can", {150, 150, 150}},
      {12, "ball", {255, 110, 0}},
  };
  ClassTable t;
  t.add(ClassInfo{kSeedBackgroundClass, "background", Rgb{40, 40, 40}});
  for (int c = 0; c < categories; ++c) t.add(kCategories[c]);
  return t;
}

}  // namespace tof::labels

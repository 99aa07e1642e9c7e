#pragma once
// The classes of the seed data sets: background, the first seed's seven table-top categories
// and the four more of the second seed. A new project can start with them (the "seed" class
// preset) and the synthetic world labels its scenes with them, so both read this one table.
#include <cstdint>

#include "core/labels/class_table.h"

namespace tof::labels {

/// cup, apple, bin, book, computer mouse, puncher, stapler.
constexpr int kFirstSeedCategories = 7;
/// The first seed's seven, then bowl, bottle, can, ball.
constexpr int kSecondSeedCategories = 11;
constexpr std::uint16_t kSeedBackgroundClass = 1;

/// Background (id 1) and the first `categories` categories as ids 2, 3, ... in the order above.
/// InvalidArgumentError outside 1..kSecondSeedCategories.
ClassTable seedClasses(int categories = kFirstSeedCategories);

}  // namespace tof::labels

#pragma once
// The synthetic world: a room with a textured table, the seven object categories of the first
// seed and four more to reach the second seed's eleven (four instances each), and calibration
// checkerboards.
#include <Eigen/Geometry>
#include <string>

#include "core/labels/class_table.h"
#include "core/labels/seed_classes.h"
#include "core/synth/scene.h"

namespace tof::synth {

/// The seed data sets' categories (core/labels/seed_classes.h), in the order of their class ids.
enum class Category { Cup, Apple, Bin, Book, Mouse, Puncher, Stapler, Bowl, Bottle, Can, Ball };
/// The first seed's seven: what object-views and object-mix scenes hold.
constexpr int kCategoryCount = labels::kFirstSeedCategories;
/// All eleven (the second seed's count): what tabletop-objects scenes hold.
constexpr int kTabletopCategoryCount = labels::kSecondSeedCategories;
constexpr int kInstancesPerCategory = 4;

/// Class ids of the table-top scenes: background 1, then the categories in enum order.
constexpr std::uint16_t kBackgroundClass = labels::kSeedBackgroundClass;
std::uint16_t classIdOf(Category c);
std::string categoryName(Category c);
/// Background and the first `categories` categories (kCategoryCount or kTabletopCategoryCount):
/// seedClasses(categories).
labels::ClassTable tabletopClasses(int categories = kCategoryCount);

/// Class table of checkerboard scenes: background 1, checkerboard 2.
constexpr std::uint16_t kCheckerboardClass = 2;
labels::ClassTable checkerboardClasses();

/// Half the footprint diagonal of an instance, for placing objects apart (metres).
double footprintRadius(Category c, int instance);

/// An object standing on the table at (x, y) with the given yaw (radians) about the up axis.
Object makeObject(Category c, int instance, double x, double y, double yaw);

/// Table (1.6 x 1.0 m top at z = 0, its centre at the origin), floor and a wall behind,
/// all of class background.
void addRoom(Scene& scene);

struct BoardSpec {
  int innerCols = 9, innerRows = 6;  ///< inner corners; odd x even, so no view is ambiguous
  double square = 0.04;              ///< metres
  double margin = 0.03;              ///< white border beyond the outer squares
  /// Near-infrared albedo of the black squares and of the white ones (the ToF camera's view):
  /// laser toner is dark in IR; inkjet ink often reflects it (a low-contrast board).
  double darkNir = 0.06, lightNir = 0.9;
};

/// A board whose frame has its origin at the first inner corner, x along the columns, y along
/// the rows and z into the board (OpenCV's object-point convention); its front face is z = 0.
Object makeCheckerboard(const BoardSpec& spec, const Eigen::Isometry3d& worldFromBoard);

}  // namespace tof::synth

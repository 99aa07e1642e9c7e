#include "core/calib/image_sets.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "core/serial/natural_order.h"

namespace tof::calib {
namespace {

bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

}  // namespace

std::string cameraOfImage(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  while (!stem.empty() && (isDigit(stem.back()) || stem.back() == '_' || stem.back() == '-')) stem.pop_back();
  return stem;
}

std::vector<std::vector<std::string>> splitImagesByCamera(const std::vector<std::string>& files) {
  std::map<std::string, std::vector<std::string>> groups;
  for (const std::string& f : files) groups[cameraOfImage(f)].push_back(f);
  auto sorted = [](std::vector<std::string> l) {
    std::sort(l.begin(), l.end(), serial::naturalLess);
    return l;
  };
  if (groups.size() == 2 && groups.begin()->second.size() == std::next(groups.begin())->second.size())
    return {sorted(groups.begin()->second), sorted(std::next(groups.begin())->second)};
  return {sorted(files)};
}

}  // namespace tof::calib

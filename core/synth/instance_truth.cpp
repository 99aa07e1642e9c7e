#include "core/synth/instance_truth.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <vector>

#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/serial/json_file.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/synth/objects.h"

namespace fs = std::filesystem;

namespace tof::synth {
namespace {
constexpr const char* kIndexFile = "instances.json";
constexpr const char* kIndexFormat = "tofworkbench.synthetic-instances";
}  // namespace

cv::Mat renderInstances(const Scene& scene, const CameraModel& tof) {
  std::vector<std::uint16_t> instanceOf(scene.objects.size(), 0);
  std::uint16_t next = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].classId != kBackgroundClass) instanceOf[i] = ++next;
  const cv::Mat rays = rayMap(tof);
  cv::Mat out = cv::Mat::zeros(tof.height(), tof.width(), CV_16UC1);
  const Eigen::Matrix3d R = scene.worldFromTof.linear();
  const Eigen::Vector3d origin = scene.worldFromTof.translation();
  tbb::parallel_for(tbb::blocked_range<int>(0, out.rows), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < out.cols; ++x) {
        const cv::Vec3f r = rays.at<cv::Vec3f>(y, x);
        if (castRay(scene, origin, (R * Eigen::Vector3d(r[0], r[1], r[2])).normalized(), hit) && hit.objectIndex >= 0)
          out.at<std::uint16_t>(y, x) = instanceOf[static_cast<size_t>(hit.objectIndex)];
      }
  });
  return out;
}

std::vector<TruthInstance> truthInstances(const Scene& scene) {
  std::vector<TruthInstance> out;
  std::uint16_t next = 0;
  for (const Object& o : scene.objects) {
    if (o.classId == kBackgroundClass) continue;
    TruthInstance t;
    t.id = ++next;
    t.classId = o.classId;
    t.className = categoryName(static_cast<Category>(o.classId - classIdOf(Category::Cup)));
    t.instance = o.instance;
    out.push_back(t);
  }
  return out;
}

std::string instanceMaskPath(const std::string& folder, int frame) {
  return (fs::path(folder) / "instances" / frameFileName(frame, ".png")).string();
}

bool hasInstanceTruth(const std::string& folder) { return fs::exists(fs::path(folder) / kIndexFile); }

void writeInstanceIndex(const std::string& folder, const std::vector<std::vector<TruthInstance>>& frames) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t f = 0; f < frames.size(); ++f) {
    nlohmann::json objects = nlohmann::json::array();
    for (const TruthInstance& t : frames[f])
      objects.push_back({{"id", t.id}, {"class_id", t.classId}, {"class", t.className}, {"instance", t.instance}});
    list.push_back({{"frame", f}, {"objects", objects}});
  }
  detail::writeJsonFile((fs::path(folder) / kIndexFile).string(), {{"format", kIndexFormat}, {"version", 1}, {"frames", list}});
}

std::vector<std::vector<TruthInstance>> readInstanceIndex(const std::string& folder) {
  const std::string path = (fs::path(folder) / kIndexFile).string();
  const nlohmann::json j = detail::readJsonFile(path);
  detail::checkFormat(j, kIndexFormat, 1, path);
  const nlohmann::json& frames = detail::field(j, "frames", path);
  if (!frames.is_array()) throw BadInputError(path, "\"frames\" is not a list");
  std::vector<std::vector<TruthInstance>> out;
  for (const auto& jf : frames) {
    std::vector<TruthInstance> list;
    const nlohmann::json& objects = detail::field(jf, "objects", path);
    if (!objects.is_array()) throw BadInputError(path, "frame " + std::to_string(out.size()) + ": \"objects\" is not a list");
    for (const auto& jo : objects) {
      TruthInstance t;
      const int id = detail::intField(jo, "id", path), classId = detail::intField(jo, "class_id", path);
      if (id < 1 || id > 65535 || classId < 0 || classId > 65535)
        throw BadInputError(path, "frame " + std::to_string(out.size()) + ": object id or class_id out of range");
      t.id = static_cast<std::uint16_t>(id);
      t.classId = static_cast<std::uint16_t>(classId);
      t.className = detail::stringField(jo, "class", path);
      t.instance = detail::intField(jo, "instance", path);
      list.push_back(t);
    }
    out.push_back(std::move(list));
  }
  return out;
}

cv::Mat readInstanceMask(const std::string& folder, int frame, int width, int height) {
  ImageExpectation e;
  e.width = width, e.height = height, e.type = CV_16UC1, e.role = "instance mask";
  return readImageChecked(instanceMaskPath(folder, frame), e);
}

}  // namespace tof::synth

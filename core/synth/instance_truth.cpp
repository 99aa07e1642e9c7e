#include "core/synth/instance_truth.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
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

cv::Mat renderInstances(const Scene& scene, const CameraModel& tof, cv::Mat* hitPoints) {
  std::vector<std::uint16_t> instanceOf(scene.objects.size(), 0);
  std::uint16_t next = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].classId != kBackgroundClass) instanceOf[i] = ++next;
  const cv::Mat rays = geometry::rayMap(tof);
  cv::Mat out = cv::Mat::zeros(tof.height(), tof.width(), CV_16UC1);
  if (hitPoints) hitPoints->create(tof.height(), tof.width(), CV_32FC3);
  const Eigen::Matrix3d R = scene.worldFromTof.linear();
  const Eigen::Vector3d origin = scene.worldFromTof.translation();
  tbb::parallel_for(tbb::blocked_range<int>(0, out.rows), [&](const tbb::blocked_range<int>& rows) {
    Hit hit;
    for (int y = rows.begin(); y != rows.end(); ++y)
      for (int x = 0; x < out.cols; ++x) {
        const cv::Vec3f r = rays.at<cv::Vec3f>(y, x);
        const bool hitSomething = castRay(scene, origin, (R * Eigen::Vector3d(r[0], r[1], r[2])).normalized(), hit);
        if (hitSomething && hit.objectIndex >= 0) out.at<std::uint16_t>(y, x) = instanceOf[static_cast<size_t>(hit.objectIndex)];
        if (hitPoints) {
          // The ray's unit direction in the ToF frame times its parameter: the hit point there.
          const Eigen::Vector3d p = hit.t * Eigen::Vector3d(r[0], r[1], r[2]).normalized();
          hitPoints->at<cv::Vec3f>(y, x) = hitSomething ? cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()))
                                                        : cv::Vec3f(NAN, NAN, NAN);
        }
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

std::vector<TruthInstance> truthInstancesWithPoses(const Scene& scene, const cv::Mat& instances, const cv::Mat& hitPoints) {
  std::vector<TruthInstance> out = truthInstances(scene);
  std::vector<Eigen::Vector3d> sum(out.size() + 1, Eigen::Vector3d::Zero());
  std::vector<int> count(out.size() + 1, 0);
  for (int y = 0; y < instances.rows; ++y)
    for (int x = 0; x < instances.cols; ++x) {
      const std::uint16_t id = instances.at<std::uint16_t>(y, x);
      const cv::Vec3f p = hitPoints.at<cv::Vec3f>(y, x);
      if (id == 0 || id > out.size() || !std::isfinite(p[2])) continue;
      sum[id] += Eigen::Vector3d(p[0], p[1], p[2]);
      ++count[id];
    }
  const Eigen::Isometry3d tofFromWorld = scene.worldFromTof.inverse();
  size_t k = 0;
  for (const Object& o : scene.objects) {
    if (o.classId == kBackgroundClass) continue;
    TruthInstance& t = out[k++];
    t.hasPose = true;
    t.pixels = count[t.id];
    if (t.pixels > 0) t.centroid = sum[t.id] / t.pixels;
    // The object's frame is its first part's (makeObject builds every part from the object's pose).
    const Eigen::Isometry3d pose = tofFromWorld * o.pose;
    t.position = pose.translation();
    t.rotation = pose.linear();
  }
  return out;
}

std::string instanceMaskPath(const std::string& folder, int frame) {
  return (fs::path(folder) / "instances" / io::frameFileName(frame, ".png")).string();
}

bool hasInstanceTruth(const std::string& folder) { return fs::exists(fs::path(folder) / kIndexFile); }

void writeInstanceIndex(const std::string& folder, const std::vector<std::vector<TruthInstance>>& frames) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t f = 0; f < frames.size(); ++f) {
    nlohmann::json objects = nlohmann::json::array();
    for (const TruthInstance& t : frames[f]) {
      nlohmann::json o = {{"id", t.id}, {"class_id", t.classId}, {"class", t.className}, {"instance", t.instance}};
      if (t.hasPose) {
        const Eigen::Matrix3d& R = t.rotation;
        o["pixels"] = t.pixels;
        o["centroid"] = {t.centroid.x(), t.centroid.y(), t.centroid.z()};
        o["position"] = {t.position.x(), t.position.y(), t.position.z()};
        o["rotation"] = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
      }
      objects.push_back(o);
    }
    list.push_back({{"frame", f}, {"objects", objects}});
  }
  serial::writeJsonFile((fs::path(folder) / kIndexFile).string(), {{"format", kIndexFormat}, {"version", 1}, {"frames", list}});
}

std::vector<std::vector<TruthInstance>> readInstanceIndex(const std::string& folder) {
  const std::string path = (fs::path(folder) / kIndexFile).string();
  const nlohmann::json j = serial::readJsonFile(path);
  serial::checkFormat(j, kIndexFormat, 1, path);
  const nlohmann::json& frames = serial::field(j, "frames", path);
  if (!frames.is_array()) throw BadInputError(path, "\"frames\" is not a list");
  std::vector<std::vector<TruthInstance>> out;
  for (const auto& jf : frames) {
    std::vector<TruthInstance> list;
    const nlohmann::json& objects = serial::field(jf, "objects", path);
    if (!objects.is_array()) throw BadInputError(path, "frame " + std::to_string(out.size()) + ": \"objects\" is not a list");
    for (const auto& jo : objects) {
      TruthInstance t;
      const int id = serial::intField(jo, "id", path), classId = serial::intField(jo, "class_id", path);
      if (id < 1 || id > 65535 || classId < 0 || classId > 65535)
        throw BadInputError(path, "frame " + std::to_string(out.size()) + ": object id or class_id out of range");
      t.id = static_cast<std::uint16_t>(id);
      t.classId = static_cast<std::uint16_t>(classId);
      t.className = serial::stringField(jo, "class", path);
      t.instance = serial::intField(jo, "instance", path);
      if (jo.contains("centroid")) {  // object-track recordings
        auto vec = [&](const char* name, size_t n) {
          const nlohmann::json& v = serial::field(jo, name, path);
          if (!v.is_array() || v.size() != n)
            throw BadInputError(path, "frame " + std::to_string(out.size()) + ": \"" + name + "\" is not a list of " + std::to_string(n) + " numbers");
          std::vector<double> d;
          for (const auto& x : v) {
            if (!x.is_number()) throw BadInputError(path, "frame " + std::to_string(out.size()) + ": \"" + name + "\" holds a non-number");
            d.push_back(x.get<double>());
          }
          return d;
        };
        const auto c = vec("centroid", 3), p = vec("position", 3), r = vec("rotation", 9);
        t.hasPose = true;
        t.pixels = serial::intField(jo, "pixels", path);
        t.centroid = Eigen::Vector3d(c[0], c[1], c[2]);
        t.position = Eigen::Vector3d(p[0], p[1], p[2]);
        for (int i = 0; i < 9; ++i) t.rotation(i / 3, i % 3) = r[static_cast<size_t>(i)];
      }
      list.push_back(t);
    }
    out.push_back(std::move(list));
  }
  return out;
}

cv::Mat readInstanceMask(const std::string& folder, int frame, int width, int height) {
  io::ImageExpectation e;
  e.width = width, e.height = height, e.type = CV_16UC1, e.role = "instance mask";
  return io::readImageChecked(instanceMaskPath(folder, frame), e);
}

}  // namespace tof::synth

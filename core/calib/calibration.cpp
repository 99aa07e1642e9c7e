#include "core/calib/calibration.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/calib/detail/opencv_camera.h"
#include "core/calib/rig_adjustment.h"
#include "core/error/errors.h"
#include "core/io/image_io.h"
#include "core/serial/atomic_file.h"
#include "core/io/recording.h"

namespace tof::calib {
namespace {

using detail::cameraMatrix;
using detail::distCoeffs;
using detail::poseFromRodrigues;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Angle at b between b->a and b->c.
double angleAt(cv::Point2f a, cv::Point2f b, cv::Point2f c) {
  const cv::Point2f u = a - b, v = c - b;
  return std::acos(std::clamp(u.dot(v) / (std::hypot(u.x, u.y) * std::hypot(v.x, v.y)), -1.0f, 1.0f));
}

Coverage coverageOf(const std::vector<std::vector<cv::Point2f>>& views, cv::Size size, const CheckerboardSpec& spec) {
  Coverage cov;
  if (views.empty()) return cov;
  // ROS camera_calibration's measures and ranges: x, y, size and skew of each view, and how
  // much of each range the views span.
  std::vector<double> xs, ys, sizes, skews;
  std::vector<bool> cells(100, false);
  for (const auto& c : views) {
    const cv::Point2f ul = c.front(), ur = c[static_cast<size_t>(spec.cols - 1)], dl = c[c.size() - static_cast<size_t>(spec.cols)],
                      dr = c.back();
    std::vector<cv::Point2f> quad = {ul, ur, dr, dl};
    const double area = std::abs(cv::contourArea(quad));
    cv::Point2f mean(0, 0);
    for (const auto& p : c) {
      mean += p;
      const int gx = std::clamp(static_cast<int>(10 * p.x / size.width), 0, 9), gy = std::clamp(static_cast<int>(10 * p.y / size.height), 0, 9);
      cells[static_cast<size_t>(gy * 10 + gx)] = true;
    }
    mean /= static_cast<float>(c.size());
    const double border = std::sqrt(area);
    xs.push_back(std::clamp((mean.x - border / 2) / (size.width - border), 0.0, 1.0));
    ys.push_back(std::clamp((mean.y - border / 2) / (size.height - border), 0.0, 1.0));
    sizes.push_back(std::sqrt(area / (size.width * static_cast<double>(size.height))));
    skews.push_back(std::min(1.0, 2.0 * std::abs(M_PI / 2 - angleAt(ul, ur, dr))));
  }
  auto span = [](const std::vector<double>& v, double range) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return std::min(1.0, (*hi - *lo) / range);
  };
  cov.x = span(xs, 0.7);
  cov.y = span(ys, 0.7);
  cov.size = span(sizes, 0.4);
  cov.skew = span(skews, 0.5);
  cov.gridFraction = std::count(cells.begin(), cells.end(), true) / 100.0;
  return cov;
}

/// The reasons views failed, each with how many views and the first one: " (3 views, e.g.
/// frame 0: no 9x6 board found ...; 1 view, frame 7: found 9x6 corners inside a bigger board)".
std::string joinFailures(const std::vector<BoardDetection>& views, const std::vector<std::string>& names) {
  std::vector<std::pair<std::string, std::pair<int, std::string>>> reasons;  // reason -> (count, first view)
  for (size_t i = 0; i < views.size(); ++i) {
    if (views[i].found) continue;
    auto it = std::find_if(reasons.begin(), reasons.end(), [&](const auto& r) { return r.first == views[i].failure; });
    if (it == reasons.end())
      reasons.push_back({views[i].failure, {1, names[i]}});
    else
      ++it->second.first;
  }
  std::ostringstream s;
  for (size_t k = 0; k < reasons.size(); ++k) {
    const auto& [reason, seen] = reasons[k];
    s << (k ? "; " : " (") << seen.first << (seen.first == 1 ? " view, " : " views, e.g. ") << seen.second << ": " << reason;
  }
  if (!reasons.empty()) s << ")";
  return s.str();
}

}  // namespace

IntrinsicsResult calibrateIntrinsics(const std::string& cameraName, const std::vector<BoardDetection>& views,
                                     const std::vector<std::string>& viewNames, const CheckerboardSpec& spec,
                                     const IntrinsicsOptions& options, const std::vector<bool>& excluded) {
  spec.validate();
  if (viewNames.size() != views.size()) throw InvalidArgumentError("calibrateIntrinsics: one name per view");
  IntrinsicsResult result;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  std::vector<size_t> used;
  cv::Size size;
  for (size_t i = 0; i < views.size(); ++i) {
    ViewResult v;
    v.name = viewNames[i];
    const bool skip = i < excluded.size() && excluded[i];
    if (views[i].found && !skip) {
      if (size.area() == 0) size = views[i].imageSize;
      if (views[i].imageSize != size)
        throw CalibrationError(cameraName + ": view " + viewNames[i] + " is " + std::to_string(views[i].imageSize.width) + "x" +
                               std::to_string(views[i].imageSize.height) + " but the others are " +
                               std::to_string(size.width) + "x" + std::to_string(size.height) +
                               "; all views of one camera must have one size");
      v.used = true;
      object.push_back(spec.objectPoints());
      image.push_back(views[i].corners);
      used.push_back(i);
    }
    result.views.push_back(v);
  }
  if (static_cast<int>(used.size()) < options.minViews)
    throw CalibrationError(cameraName + ": the board was found in " + std::to_string(used.size()) + " of " +
                           std::to_string(views.size()) + " views, at least " + std::to_string(options.minViews) +
                           " are needed" + joinFailures(views, viewNames) +
                           ". Check the board size, and show the whole board in more views.");

  int flags = 0;
  if (options.model == DistortionModel::Rational) flags |= cv::CALIB_RATIONAL_MODEL;
  if (options.fixPrincipalPoint) flags |= cv::CALIB_FIX_PRINCIPAL_POINT;
  if (options.fixAspectRatio) flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (options.zeroTangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F), D, stdIntr, stdExtr, perView;
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    result.rmsError = cv::calibrateCamera(object, image, size, K, D, rvecs, tvecs, stdIntr, stdExtr, perView, flags,
                                          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  } catch (const cv::Exception& e) {
    throw CalibrationError(cameraName + ": OpenCV could not calibrate (" + e.err +
                           "); vary the board's distance and tilt across the views");
  }

  // Degenerate sets: every board seen at (nearly) the same tilt leaves focal length and
  // distortion undetermined.
  double widest = 0;
  for (size_t a = 0; a < rvecs.size(); ++a)
    for (size_t b = a + 1; b < rvecs.size(); ++b) {
      const Eigen::Vector3d na = poseFromRodrigues(rvecs[a], tvecs[a]).linear().col(2), nb = poseFromRodrigues(rvecs[b], tvecs[b]).linear().col(2);
      widest = std::max(widest, std::acos(std::clamp(na.dot(nb), -1.0, 1.0)) * 180 / M_PI);
    }
  if (widest < 5)
    throw CalibrationError(cameraName + ": tilt the board more; all " + std::to_string(used.size()) +
                           " views are within " + std::to_string(static_cast<int>(std::ceil(widest))) +
                           " degrees of each other");

  Intrinsics k{K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2)};
  Distortion dist;
  for (int i = 0; i < std::min(8, D.cols * D.rows); ++i) dist.coeffs[static_cast<size_t>(i)] = D.at<double>(i);
  result.camera = CameraModel(cameraName, size.width, size.height, k, dist);
  const int nStd = options.model == DistortionModel::Rational ? 12 : 9;
  for (int i = 0; i < nStd && i < stdIntr.rows; ++i) result.stdDeviations.push_back(stdIntr.at<double>(i));

  std::vector<double> rms;
  for (size_t u = 0; u < used.size(); ++u) {
    ViewResult& v = result.views[used[u]];
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object[u], rvecs[u], tvecs[u], K, D, projected);
    double sum = 0;
    for (size_t c = 0; c < projected.size(); ++c) {
      const double e = cv::norm(projected[c] - image[u][c]);
      v.cornerErrors.push_back(e);
      sum += e * e;
    }
    v.rmsError = std::sqrt(sum / static_cast<double>(projected.size()));
    v.cameraFromBoard = poseFromRodrigues(rvecs[u], tvecs[u]);
    rms.push_back(v.rmsError);
  }
  const double typical = median(rms);
  for (size_t u : used) result.views[u].outlier = result.views[u].rmsError > options.outlierFactor * typical;
  result.coverage = coverageOf(image, size, spec);
  return result;
}

StereoResult calibrateStereo(const std::vector<BoardDetection>& cam1, const std::vector<BoardDetection>& cam2,
                             const CameraModel& model1, const CameraModel& model2, const CheckerboardSpec& spec,
                             const std::vector<bool>& excluded) {
  if (cam1.size() != cam2.size()) throw InvalidArgumentError("calibrateStereo: both cameras need the same views");
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> img1, img2;
  for (size_t i = 0; i < cam1.size(); ++i) {
    if (!cam1[i].found || !cam2[i].found || (i < excluded.size() && excluded[i])) continue;
    object.push_back(spec.objectPoints());
    img1.push_back(cam1[i].corners);
    img2.push_back(cam2[i].corners);
  }
  if (object.size() < 3)
    throw CalibrationError("cameras '" + model1.name() + "' and '" + model2.name() + "' both saw the board in only " +
                           std::to_string(object.size()) + " views; at least 3 are needed for their relative pose");
  cv::Mat K1 = cameraMatrix(model1), D1 = distCoeffs(model1), K2 = cameraMatrix(model2), D2 = distCoeffs(model2);
  cv::Mat R, T, E, F, perView;
  StereoResult r;
  try {
    // The images of the two cameras differ in size; OpenCV uses the size only for initial
    // guesses, which CALIB_FIX_INTRINSIC does not need.
    r.rmsError = cv::stereoCalibrate(object, img1, img2, K1, D1, K2, D2, cv::Size(model1.width(), model1.height()), R, T,
                                     E, F, perView, cv::CALIB_FIX_INTRINSIC,
                                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  } catch (const cv::Exception& e) {
    throw CalibrationError("stereo calibration of '" + model1.name() + "' and '" + model2.name() + "' failed: " + e.err);
  }
  cv::Mat rvec;
  cv::Rodrigues(R, rvec);
  r.colourFromTof = poseFromRodrigues(rvec, T);
  r.viewsUsed = static_cast<int>(object.size());

  for (int i = 0; i < perView.rows; ++i) r.viewErrors.push_back(0.5 * (perView.at<double>(i, 0) + perView.at<double>(i, 1)));
  return r;
}

RigDetections detectBoards(const std::string& recordingFolder, const CheckerboardSpec& spec, const JobControl& job) {
  spec.validate();
  const io::RecordingReader reader(recordingFolder);
  const int n = reader.frameCount();
  const size_t cameras = 1 + reader.rig().colour.size();
  RigDetections out;
  out.rig = reader.rig();
  out.cameras.assign(cameras, std::vector<BoardDetection>(static_cast<size_t>(n)));
  for (int i = 0; i < n; ++i) out.viewNames.push_back("frame " + std::to_string(i));
  std::atomic<long> done{0};
  const long total = static_cast<long>(n) * static_cast<long>(cameras);
  std::atomic<bool> cancelled{false};
  // Detection dominates the run time; the frames are independent.
  tbb::parallel_for(0, n, [&](int i) {
    if (cancelled || (job.cancel && job.cancel->isCancelled())) {
      cancelled = true;
      return;
    }
    const io::Frame f = reader.readFrame(i);
    for (size_t c = 0; c < cameras; ++c) {
      out.cameras[c][static_cast<size_t>(i)] = detectCheckerboard(c == 0 ? f.amplitude : f.colour[c - 1], spec);
      job.report(++done, total, "finding the board in frame " + std::to_string(i));
    }
  });
  job.checkCancelled();
  if (cancelled) throw CancelledError();
  return out;
}

RigDetections detectBoardsInImages(const std::vector<std::vector<std::string>>& images, const CheckerboardSpec& spec,
                                   const JobControl& job) {
  spec.validate();
  if (images.empty() || images[0].empty()) throw InvalidArgumentError("no images to calibrate from");
  for (size_t c = 1; c < images.size(); ++c)
    if (images[c].size() != images[0].size())
      throw InvalidArgumentError("camera " + std::to_string(c + 1) + " has " + std::to_string(images[c].size()) +
                                 " images, camera 1 has " + std::to_string(images[0].size()) +
                                 ": give each camera the same views, in the same order");
  const size_t cameras = images.size(), n = images[0].size();
  RigDetections out;
  out.cameras.assign(cameras, std::vector<BoardDetection>(n));
  for (const auto& f : images[0]) out.viewNames.push_back(std::filesystem::path(f).filename().string());
  std::vector<cv::Size> sizes(cameras);
  std::atomic<long> done{0};
  const long total = static_cast<long>(n * cameras);
  std::mutex sizeMutex;
  std::exception_ptr failure;
  tbb::parallel_for(size_t(0), n * cameras, [&](size_t k) {
    const size_t c = k / n, i = k % n;
    if (job.cancel && job.cancel->isCancelled()) return;
    try {
      const cv::Mat img = io::readImageChecked(images[c][i], {0, 0, -1, "calibration"});
      {
        std::lock_guard<std::mutex> lock(sizeMutex);
        if (sizes[c].empty()) sizes[c] = img.size();
      }
      out.cameras[c][i] = detectCheckerboard(img, spec);
    } catch (...) {
      std::lock_guard<std::mutex> lock(sizeMutex);
      if (!failure) failure = std::current_exception();
    }
    job.report(++done, total, "finding the board in " + std::filesystem::path(images[c][i]).filename().string());
  });
  job.checkCancelled();
  if (failure) std::rethrow_exception(failure);
  // Every image of a camera must have that camera's size (the first one read sets it).
  for (size_t c = 0; c < cameras; ++c) {
    const cv::Size first = out.cameras[c][0].imageSize;
    for (size_t i = 0; i < n; ++i)
      if (out.cameras[c][i].imageSize != first)
        throw BadInputError(images[c][i], "is " + std::to_string(out.cameras[c][i].imageSize.width) + "x" +
                                              std::to_string(out.cameras[c][i].imageSize.height) + ", the camera's other images are " +
                                              std::to_string(first.width) + "x" + std::to_string(first.height) +
                                              ": one camera's images must all have one size");
  }
  // Nominal cameras: a 60-degree guess, centred; the calibration replaces it.
  auto nameOf = [&](size_t c) {
    std::string prefix = std::filesystem::path(images[c][0]).stem().string();
    for (const auto& f : images[c]) {
      const std::string stem = std::filesystem::path(f).stem().string();
      size_t k = 0;
      while (k < prefix.size() && k < stem.size() && prefix[k] == stem[k]) ++k;
      prefix.resize(k);
    }
    while (!prefix.empty() && (std::isdigit(static_cast<unsigned char>(prefix.back())) || prefix.back() == '_' || prefix.back() == '-'))
      prefix.pop_back();
    return prefix.empty() ? "camera" + std::to_string(c + 1) : prefix;
  };
  auto nominal = [&](size_t c) {
    const cv::Size sz = out.cameras[c][0].imageSize;
    const double f = 0.5 * sz.width / std::tan(30.0 * M_PI / 180.0);
    return CameraModel(nameOf(c), sz.width, sz.height, {f, f, (sz.width - 1) / 2.0, (sz.height - 1) / 2.0});
  };
  out.rig.name = "cameras from " + std::to_string(n) + " views";
  out.rig.tof = nominal(0);
  for (size_t c = 1; c < cameras; ++c) out.rig.colour.push_back(ColourCamera{nominal(c), Eigen::Isometry3d::Identity()});
  return out;
}

RigCalibration calibrateFromDetections(const RigDetections& d, const CheckerboardSpec& spec,
                                       const IntrinsicsOptions& options, const std::vector<std::vector<bool>>& userExcluded,
                                       const JobControl& job) {
  const size_t colourCount = d.rig.colour.size();
  if (d.cameras.size() != 1 + colourCount) throw InvalidArgumentError("calibrateFromDetections: one detection list per camera");
  RigCalibration out;
  out.tofDetections = d.cameras[0];
  out.colourDetections.assign(d.cameras.begin() + 1, d.cameras.end());
  out.rig = d.rig;
  out.rig.name = d.rig.name + " (calibrated)";
  auto userOut = [&](size_t camera) {
    std::vector<bool> e(d.viewNames.size(), false);
    if (camera < userExcluded.size())
      for (size_t i = 0; i < e.size() && i < userExcluded[camera].size(); ++i) e[i] = userExcluded[camera][i];
    return e;
  };
  // Calibrate once without the views the user rejected; if asked, leave the flagged outliers
  // out too and calibrate again.
  auto calibrateCamera = [&](size_t camera, const std::string& name) {
    std::vector<bool> excluded = userOut(camera);
    IntrinsicsResult r = calibrateIntrinsics(name, d.cameras[camera], d.viewNames, spec, options, excluded);
    if (options.rejectOutliers) {
      bool any = false;
      for (size_t i = 0; i < r.views.size(); ++i)
        if (r.views[i].outlier) any = excluded[i] = true;
      if (any) {
        IntrinsicsResult again = calibrateIntrinsics(name, d.cameras[camera], d.viewNames, spec, options, excluded);
        // Keep the flags and the errors that earned them visible.
        for (size_t i = 0; i < again.views.size(); ++i)
          if (r.views[i].outlier) {
            again.views[i].outlier = true;
            again.views[i].rmsError = r.views[i].rmsError;
            again.views[i].cornerErrors = r.views[i].cornerErrors;
          }
        r = again;
      }
    }
    out.excluded.push_back(excluded);
    return r;
  };
  out.tof = calibrateCamera(0, d.rig.tof.name());
  out.rig.tof = out.tof.camera;
  for (size_t c = 0; c < colourCount; ++c) {
    job.checkCancelled();
    out.colour.push_back(calibrateCamera(c + 1, d.rig.colour[c].camera.name()));
    std::vector<bool> either = out.excluded[c + 1];
    for (size_t i = 0; i < either.size(); ++i) either[i] = either[i] || out.excluded[0][i];
    out.stereo.push_back(calibrateStereo(out.tofDetections, out.colourDetections[c], out.tof.camera, out.colour[c].camera,
                                         spec, either));
    out.rig.colour[c].camera = out.colour[c].camera;
    out.rig.colour[c].colourFromTof = out.stereo[c].colourFromTof;
  }
  if (options.jointRefinement) {
    job.checkCancelled();
    const RigAdjustmentResult joint = adjustRig(out.rig, d.cameras, out.excluded, spec, options.model == DistortionModel::Rational);
    out.rig.tof = joint.rig.tof;
    out.rig.colour = joint.rig.colour;
    out.jointRmsError = joint.rmsError;
  }
  return out;
}

RigCalibration calibrateRig(const std::string& recordingFolder, const CheckerboardSpec& spec,
                            const IntrinsicsOptions& options, const JobControl& job) {
  return calibrateFromDetections(detectBoards(recordingFolder, spec, job), spec, options, {}, job);
}

void writeOpenCvYaml(const CameraModel& camera, const std::string& path) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "camera_name" << camera.name();
  fs << "image_width" << camera.width() << "image_height" << camera.height();
  fs << "camera_matrix" << cameraMatrix(camera);
  fs << "distortion_coefficients" << distCoeffs(camera);
  serial::writeFileAtomic(path, fs.releaseAndGetString());
}

void writeRosCameraInfo(const CameraModel& camera, const std::string& path) {
  const auto& k = camera.intrinsics();
  const bool rational = camera.distortion().isRational();
  std::ostringstream s;
  s.precision(10);
  s << "image_width: " << camera.width() << "\nimage_height: " << camera.height() << "\ncamera_name: " << camera.name()
    << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << k.fx << ", 0, " << k.cx << ", 0, " << k.fy << ", " << k.cy
    << ", 0, 0, 1]\ndistortion_model: " << (rational ? "rational_polynomial" : "plumb_bob")
    << "\ndistortion_coefficients:\n  rows: 1\n  cols: " << (rational ? 8 : 5) << "\n  data: [";
  for (int i = 0; i < (rational ? 8 : 5); ++i) s << (i ? ", " : "") << camera.distortion().coeffs[static_cast<size_t>(i)];
  s << "]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
    << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << k.fx << ", 0, " << k.cx << ", 0, 0, " << k.fy << ", " << k.cy
    << ", 0, 0, 0, 1, 0]\n";
  serial::writeFileAtomic(path, s.str());
}

int exportCameraYaml(const Rig& rig, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw WriteError(folder, "cannot create folder: " + ec.message());
  std::vector<const CameraModel*> cams = {&rig.tof};
  for (const auto& c : rig.colour) cams.push_back(&c.camera);
  for (const CameraModel* c : cams) {
    const std::filesystem::path base = std::filesystem::path(folder) / c->name();
    writeOpenCvYaml(*c, base.string() + "_opencv.yml");
    writeRosCameraInfo(*c, base.string() + "_camera_info.yaml");
  }
  return static_cast<int>(cams.size());
}

}  // namespace tof::calib

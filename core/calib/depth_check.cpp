#include "core/calib/depth_check.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "core/calib/detail/opencv_camera.h"
#include "core/error/errors.h"
#include "core/geometry/point_cloud.h"
#include "core/io/recording.h"

namespace tof::calib {
DepthCheckResult checkToFDepth(const std::string& recordingFolder, const Rig& rig, const CheckerboardSpec& spec, int degree,
                               size_t colourCamera, const JobControl& job) {
  spec.validate();
  if (degree < 0 || degree > 4) throw InvalidArgumentError("the depth correction's degree must be 0..4");
  if (colourCamera >= rig.colour.size()) throw InvalidArgumentError("the rig has no colour camera " + std::to_string(colourCamera));
  const io::RecordingReader reader(recordingFolder);
  const ColourCamera& cc = rig.colour[colourCamera];
  const cv::Mat rays = geometry::rayMap(rig.tof);
  const Eigen::Isometry3d tofFromColour = cc.colourFromTof.inverse();

  std::vector<double> measured, residual, weight;
  cv::Mat sum = cv::Mat::zeros(rays.size(), CV_64FC1), count = cv::Mat::zeros(rays.size(), CV_32SC1);
  DepthCheckResult out;
  for (int i = 0; i < reader.frameCount(); ++i) {
    job.checkCancelled();
    job.report(i + 1, reader.frameCount(), "checking depth in frame " + std::to_string(i));
    io::Frame f = reader.readFrame(i);
    if (!reader.rig().tofDepthCorrection.empty()) {
      // Judge the raw sensor: undo a correction the recording's own calibration applied (to
      // first order: the correction is evaluated at the corrected depth).
      for (int y = 0; y < f.depth.rows; ++y)
        for (int x = 0; x < f.depth.cols; ++x) {
          float& d = f.depth.at<float>(y, x);
          if (std::isfinite(d)) d = static_cast<float>(d + depthCorrectionAt(reader.rig().tofDepthCorrection, d));
        }
    }
    const BoardDetection det = detectCheckerboard(f.colour[colourCamera], spec);
    if (!det.found) continue;
    Eigen::Isometry3d colourFromBoard;
    if (!detail::boardPose(det.corners, cc.camera, spec, colourFromBoard)) continue;
    const Eigen::Isometry3d tofFromBoard = tofFromColour * colourFromBoard;
    const Eigen::Vector3d n = tofFromBoard.linear().col(2), p0 = tofFromBoard.translation();
    // The inner-corner rectangle of the board, projected into the ToF image, shrunk by a pixel
    // so that no sample mixes board and background.
    std::vector<cv::Point> outline;
    for (const auto& [c, r] : {std::pair{0, 0}, std::pair{spec.cols - 1, 0}, std::pair{spec.cols - 1, spec.rows - 1}, std::pair{0, spec.rows - 1}}) {
      Eigen::Vector2d px;
      if (!rig.tof.project(tofFromBoard * Eigen::Vector3d(c * spec.square, r * spec.square, 0), px)) continue;
      outline.emplace_back(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
    }
    if (outline.size() != 4) continue;
    cv::Mat mask = cv::Mat::zeros(rays.size(), CV_8UC1);
    cv::fillConvexPoly(mask, outline, cv::Scalar(255));
    cv::erode(mask, mask, cv::Mat());
    int used = 0;
    for (int y = 0; y < mask.rows; ++y)
      for (int x = 0; x < mask.cols; ++x) {
        const float z = f.depth.at<float>(y, x);
        if (!mask.at<std::uint8_t>(y, x) || !std::isfinite(z)) continue;
        const cv::Vec3f rv = rays.at<cv::Vec3f>(y, x);
        const Eigen::Vector3d ray(rv[0], rv[1], rv[2]);
        const double zBoard = n.dot(p0) / n.dot(ray);
        const double e = z - zBoard;
        if (std::abs(e) > 0.15) continue;  // a stray pixel, not a calibration error
        // ToF depth noise goes as 1 / amplitude: weight each sample by amplitude squared, so the
        // dark squares (ten times noisier) do not drown the bright ones.
        const double a = f.amplitude.at<std::uint16_t>(y, x);
        measured.push_back(z);
        residual.push_back(e);
        weight.push_back(a * a);
        sum.at<double>(y, x) += e;
        ++count.at<int>(y, x);
        ++used;
      }
    out.views += used > 0;
  }
  if (out.views < 2 || measured.size() < 100)
    throw CalibrationError("the colour camera found the board in " + std::to_string(out.views) +
                           " views usable for the depth check; at least 2 are needed");

  // Least squares polynomial of the measured depth, in a centred variable for conditioning.
  const double zMean = std::accumulate(measured.begin(), measured.end(), 0.0) / static_cast<double>(measured.size());
  Eigen::MatrixXd A(static_cast<Eigen::Index>(measured.size()), degree + 1);
  Eigen::VectorXd b(static_cast<Eigen::Index>(measured.size()));
  for (size_t i = 0; i < measured.size(); ++i) {
    double t = 1;
    for (int d = 0; d <= degree; ++d, t *= measured[i] - zMean) A(static_cast<Eigen::Index>(i), d) = t;
    b(static_cast<Eigen::Index>(i)) = residual[i];
    const double w = std::sqrt(weight[i]);
    A.row(static_cast<Eigen::Index>(i)) *= w;
    b(static_cast<Eigen::Index>(i)) *= w;
  }
  const Eigen::VectorXd centred = A.colPivHouseholderQr().solve(b);
  // Expand sum_d a_d (z - m)^d into plain powers of z.
  out.correction.assign(static_cast<size_t>(degree + 1), 0.0);
  for (int d = 0; d <= degree; ++d) {
    double binom = 1;
    for (int j = 0; j <= d; ++j) {
      // coefficient of z^j in (z - m)^d: C(d, j) (-m)^(d-j)
      out.correction[static_cast<size_t>(j)] += centred(d) * binom * std::pow(-zMean, d - j);
      binom = binom * (d - j) / (j + 1);
    }
  }

  // Weighted statistics, as the fit: what a bright, low-noise pixel shows.
  double sb = 0, sa = 0, mb = 0, ma = 0, n = 0;
  for (size_t i = 0; i < measured.size(); ++i) {
    const double after = residual[i] - depthCorrectionAt(out.correction, measured[i]);
    sb += weight[i] * residual[i] * residual[i];
    sa += weight[i] * after * after;
    mb += weight[i] * residual[i];
    ma += weight[i] * after;
    n += weight[i];
  }
  out.samples = static_cast<long>(measured.size());
  out.rmsBefore = std::sqrt(sb / n);
  out.rmsAfter = std::sqrt(sa / n);
  out.meanBefore = mb / n;
  out.meanAfter = ma / n;

  out.meanResidual.create(rays.size(), CV_32FC1);
  for (int y = 0; y < rays.rows; ++y)
    for (int x = 0; x < rays.cols; ++x)
      out.meanResidual.at<float>(y, x) = count.at<int>(y, x) ? static_cast<float>(sum.at<double>(y, x) / count.at<int>(y, x)) : NAN;

  const auto [lo, hi] = std::minmax_element(measured.begin(), measured.end());
  const double width = 0.1;
  for (double start = std::floor(*lo / width) * width; start < *hi; start += width) {
    DepthBin bin;
    bin.distance = start + width / 2;
    double s = 0, s2 = 0, sw = 0;
    for (size_t i = 0; i < measured.size(); ++i)
      if (measured[i] >= start && measured[i] < start + width) {
        s += weight[i] * residual[i];
        s2 += weight[i] * residual[i] * residual[i];
        sw += weight[i];
        ++bin.samples;
      }
    if (bin.samples < 50) continue;
    bin.meanOffset = s / sw;
    bin.rms = std::sqrt(s2 / sw);
    out.bins.push_back(bin);
  }
  return out;
}

}  // namespace tof::calib

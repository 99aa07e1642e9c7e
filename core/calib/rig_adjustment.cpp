#include "core/calib/rig_adjustment.h"

#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "core/calib/detail/opencv_camera.h"
#include "core/error/errors.h"

namespace tof::calib {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

Matrix3d rotationFromVector(const Vector3d& w) {
  const double a = w.norm();
  return a < 1e-15 ? Matrix3d::Identity() : Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Vector3d vectorFromRotation(const Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

/// The parameter vector: per camera [fx fy cx cy d0..d(nd-1)], per colour camera a pose
/// [w t] (colour from ToF), per view a board pose [w t] (ToF from board).
struct Layout {
  int cameras = 0, distortion = 5, views = 0;
  int intrinsicsSize() const { return 4 + distortion; }
  int camera(int c) const { return c * intrinsicsSize(); }
  int colourPose(int c) const { return cameras * intrinsicsSize() + (c - 1) * 6; }
  int view(int v) const { return cameras * intrinsicsSize() + (cameras - 1) * 6 + v * 6; }
  int size() const { return view(views); }
};

Isometry3d poseAt(const VectorXd& p, int at) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = rotationFromVector(p.segment<3>(at));
  T.translation() = p.segment<3>(at + 3);
  return T;
}

void putPose(VectorXd& p, int at, const Isometry3d& T) {
  p.segment<3>(at) = vectorFromRotation(T.linear());
  p.segment<3>(at + 3) = T.translation();
}

CameraModel cameraAt(const VectorXd& p, const Layout& L, int c, const CameraModel& like) {
  const int at = L.camera(c);
  Distortion d;
  for (int i = 0; i < L.distortion; ++i) d.coeffs[static_cast<size_t>(i)] = p[at + 4 + i];
  return CameraModel(like.name(), like.width(), like.height(), Intrinsics{p[at], p[at + 1], p[at + 2], p[at + 3]}, d);
}

struct Observation {
  int camera, view;
  const std::vector<cv::Point2f>* corners;
};

}  // namespace

RigAdjustmentResult adjustRig(const Rig& initial, const std::vector<std::vector<BoardDetection>>& detections,
                              const std::vector<std::vector<bool>>& excluded, const CheckerboardSpec& spec, bool rational) {
  Layout L;
  L.cameras = static_cast<int>(detections.size());
  L.distortion = rational ? 8 : 5;
  L.views = detections.empty() ? 0 : static_cast<int>(detections[0].size());
  if (L.cameras != static_cast<int>(1 + initial.colour.size()))
    throw InvalidArgumentError("adjustRig: one detection list per camera of the rig");
  const auto object = spec.objectPoints();
  std::vector<const CameraModel*> models = {&initial.tof};
  for (const auto& c : initial.colour) models.push_back(&c.camera);

  // Observations, and an initial board pose per view from the first camera that saw it.
  std::vector<Observation> obs;
  std::vector<int> viewIndex(static_cast<size_t>(L.views), -1);
  std::vector<Isometry3d> tofFromBoard;
  for (int v = 0; v < L.views; ++v) {
    for (int c = 0; c < L.cameras; ++c) {
      const auto& d = detections[static_cast<size_t>(c)][static_cast<size_t>(v)];
      const bool skip = c < static_cast<int>(excluded.size()) && v < static_cast<int>(excluded[static_cast<size_t>(c)].size()) &&
                        excluded[static_cast<size_t>(c)][static_cast<size_t>(v)];
      if (!d.found || skip) continue;
      if (viewIndex[static_cast<size_t>(v)] < 0) {
        Isometry3d camFromBoard;
        if (!detail::boardPose(d.corners, *models[static_cast<size_t>(c)], spec, camFromBoard)) continue;
        const Isometry3d tofFromCam = c == 0 ? Isometry3d::Identity() : initial.colour[static_cast<size_t>(c - 1)].colourFromTof.inverse();
        viewIndex[static_cast<size_t>(v)] = static_cast<int>(tofFromBoard.size());
        tofFromBoard.push_back(tofFromCam * camFromBoard);
      }
      obs.push_back({c, viewIndex[static_cast<size_t>(v)], &d.corners});
    }
  }
  L.views = static_cast<int>(tofFromBoard.size());
  if (L.views < 3) throw CalibrationError("joint rig calibration needs the board in at least 3 views");

  VectorXd p(L.size());
  for (int c = 0; c < L.cameras; ++c) {
    const auto& k = models[static_cast<size_t>(c)]->intrinsics();
    p.segment<4>(L.camera(c)) << k.fx, k.fy, k.cx, k.cy;
    for (int i = 0; i < L.distortion; ++i) p[L.camera(c) + 4 + i] = models[static_cast<size_t>(c)]->distortion().coeffs[static_cast<size_t>(i)];
    if (c > 0) putPose(p, L.colourPose(c), initial.colour[static_cast<size_t>(c - 1)].colourFromTof);
  }
  for (int v = 0; v < L.views; ++v) putPose(p, L.view(v), tofFromBoard[static_cast<size_t>(v)]);

  const int perObs = 2 * static_cast<int>(object.size());
  const int nRes = perObs * static_cast<int>(obs.size());
  auto residuals = [&](const VectorXd& q, VectorXd& r) {
    r.resize(nRes);
    std::vector<CameraModel> cams;
    for (int c = 0; c < L.cameras; ++c) cams.push_back(cameraAt(q, L, c, *models[static_cast<size_t>(c)]));
    std::vector<Isometry3d> camFromTof = {Isometry3d::Identity()};
    for (int c = 1; c < L.cameras; ++c) camFromTof.push_back(poseAt(q, L.colourPose(c)));
    for (size_t o = 0; o < obs.size(); ++o) {
      const Isometry3d T = camFromTof[static_cast<size_t>(obs[o].camera)] * poseAt(q, L.view(obs[o].view));
      for (size_t k = 0; k < object.size(); ++k) {
        Eigen::Vector2d px;
        const bool ok = cams[static_cast<size_t>(obs[o].camera)].project(T * Vector3d(object[k].x, object[k].y, object[k].z), px);
        const cv::Point2f& m = (*obs[o].corners)[k];
        const int at = static_cast<int>(o) * perObs + 2 * static_cast<int>(k);
        r[at] = ok ? px.x() - m.x : 1e3;
        r[at + 1] = ok ? px.y() - m.y : 1e3;
      }
    }
  };

  // Levenberg-Marquardt with a forward-difference Jacobian (columns in parallel).
  VectorXd r;
  residuals(p, r);
  double cost = r.squaredNorm(), lambda = 1e-3;
  Eigen::MatrixXd J(nRes, L.size());
  RigAdjustmentResult out;
  for (int it = 0; it < 30; ++it) {
    tbb::parallel_for(0, L.size(), [&](int j) {
      VectorXd q = p, rj;
      const double h = 1e-7 * std::max(1.0, std::abs(p[j]));
      q[j] += h;
      residuals(q, rj);
      J.col(j) = (rj - r) / h;
    });
    const Eigen::MatrixXd A = J.transpose() * J;
    const VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd Ad = A;
      Ad.diagonal() += lambda * A.diagonal().cwiseMax(1e-9);
      const VectorXd step = Ad.ldlt().solve(-g);
      VectorXd q = p + step, rq;
      residuals(q, rq);
      if (rq.squaredNorm() < cost) {
        const double gain = cost - rq.squaredNorm();
        p = q;
        r = rq;
        cost = rq.squaredNorm();
        lambda = std::max(1e-9, lambda / 3);
        improved = true;
        if (gain < 1e-10 * cost) it = 1000;  // converged
      } else {
        lambda *= 10;
      }
    }
    out.iterations = std::min(it, 29) + 1;
    if (!improved) break;
  }

  out.rig = initial;
  out.rig.tof = cameraAt(p, L, 0, initial.tof);
  for (int c = 1; c < L.cameras; ++c) {
    out.rig.colour[static_cast<size_t>(c - 1)].camera = cameraAt(p, L, c, initial.colour[static_cast<size_t>(c - 1)].camera);
    out.rig.colour[static_cast<size_t>(c - 1)].colourFromTof = poseAt(p, L.colourPose(c));
  }
  out.rmsError = std::sqrt(cost / (nRes / 2));
  out.cameraRms.assign(static_cast<size_t>(L.cameras), 0);
  std::vector<int> counts(static_cast<size_t>(L.cameras), 0);
  for (size_t o = 0; o < obs.size(); ++o)
    for (int k = 0; k < perObs; k += 2) {
      const int at = static_cast<int>(o) * perObs + k;
      out.cameraRms[static_cast<size_t>(obs[o].camera)] += r[at] * r[at] + r[at + 1] * r[at + 1];
      ++counts[static_cast<size_t>(obs[o].camera)];
    }
  for (size_t c = 0; c < out.cameraRms.size(); ++c) out.cameraRms[c] = counts[c] ? std::sqrt(out.cameraRms[c] / counts[c]) : 0;
  return out;
}

}  // namespace tof::calib

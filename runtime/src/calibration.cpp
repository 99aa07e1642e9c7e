#include <Eigen/Geometry>
#include <new>

#include "core/error/errors.h"
#include "runtime/src/engine.h"

namespace tof::runtime {
namespace {

CameraModel cameraOf(const std::string& name, const CameraIntrinsics& c) {
  Distortion d;
  d.coeffs = c.distortion;
  return CameraModel(name, c.width, c.height, Intrinsics{c.fx, c.fy, c.cx, c.cy}, d);
}

CameraIntrinsics intrinsicsOf(const CameraModel& c) {
  CameraIntrinsics out;
  out.width = c.width(), out.height = c.height();
  out.fx = c.intrinsics().fx, out.fy = c.intrinsics().fy, out.cx = c.intrinsics().cx, out.cy = c.intrinsics().cy;
  out.distortion = c.distortion().coeffs;
  return out;
}

}  // namespace

[[noreturn]] void rethrowAsRuntimeError() {
  try {
    throw;
  } catch (const Error&) {
    throw;
  } catch (const FileNotFoundError& e) {
    throw Error(ErrorKind::FileNotFound, e.what());
  } catch (const UnsupportedFormatError& e) {
    throw Error(ErrorKind::UnsupportedVersion, e.what());
  } catch (const BadInputError& e) {
    throw Error(ErrorKind::BadFile, e.what());
  } catch (const InvalidArgumentError& e) {
    throw Error(ErrorKind::BadInput, e.what());
  } catch (const std::bad_alloc&) {
    throw Error(ErrorKind::Internal, "out of memory");
  } catch (const std::exception& e) {
    throw Error(ErrorKind::Internal, e.what());
  }
}

Calibration::Calibration(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Calibration::Calibration(const CameraIntrinsics& tof) : impl_(std::make_unique<Impl>()) {
  translateErrors([&] {
    impl_->rig.name = "runtime";
    impl_->rig.tof = cameraOf("tof", tof);
    impl_->rig.tof.validate("the ToF camera");
  });
}

Calibration Calibration::load(const std::string& path) {
  return translateErrors([&] {
    auto impl = std::make_unique<Impl>();
    impl->rig = readRig(path);
    return Calibration(std::move(impl));
  });
}

Calibration::~Calibration() = default;
Calibration::Calibration(const Calibration& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Calibration& Calibration::operator=(const Calibration& o) {
  if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
Calibration::Calibration(Calibration&&) noexcept = default;
Calibration& Calibration::operator=(Calibration&&) noexcept = default;

void Calibration::addColourCamera(const CameraIntrinsics& camera, const std::array<double, 9>& rotation,
                                  const std::array<double, 3>& translation) {
  translateErrors([&] {
    ColourCamera c;
    c.camera = cameraOf("colour" + std::to_string(impl_->rig.colour.size()), camera);
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R(r, k) = rotation[static_cast<size_t>(r * 3 + k)];
    c.colourFromTof.linear() = R;
    c.colourFromTof.translation() = Eigen::Vector3d(translation[0], translation[1], translation[2]);
    Rig next = impl_->rig;
    next.colour.push_back(c);
    next.validate("colour camera " + std::to_string(impl_->rig.colour.size()));
    impl_->rig = std::move(next);
  });
}

void Calibration::setDepthCorrection(const std::vector<double>& coefficients) { impl_->rig.tofDepthCorrection = coefficients; }

CameraIntrinsics Calibration::tofCamera() const { return intrinsicsOf(impl_->rig.tof); }
int Calibration::colourCameraCount() const { return static_cast<int>(impl_->rig.colour.size()); }
CameraIntrinsics Calibration::colourCamera(int index) const {
  if (index < 0 || index >= colourCameraCount())
    throw Error(ErrorKind::BadInput, "no colour camera " + std::to_string(index) + " (the calibration has " +
                                         std::to_string(colourCameraCount()) + ")");
  return intrinsicsOf(impl_->rig.colour[static_cast<size_t>(index)].camera);
}

}  // namespace tof::runtime

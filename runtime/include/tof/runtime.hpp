#pragma once
// ToF Workbench runtime: applies a trained .tofforest model to one frame given as plain arrays,
// with the numbers `tofcli predict` writes for the same frame. The engine (OpenCV, Eigen, TBB,
// core's feature and forest code) stays behind this header: it names only standard types, so a
// consumer compiles against it with nothing else installed. See docs/runtime.md.
//
//   tof::runtime::Model model("cups.tofforest");
//   const auto rig = tof::runtime::Calibration::load("recording/calibration.json");
//   tof::runtime::FrameInput in;
//   in.depth = {depth, 176, 144};                 // float metres, NaN (or 0) = invalid
//   in.colour = {bgr, 640, 480};                  // if model.needsColour()
//   tof::runtime::Prediction out = model.predict(in, rig);
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__GNUC__)
#define TOF_RUNTIME_API __attribute__((visibility("default")))
#else
#define TOF_RUNTIME_API
#endif

namespace tof::runtime {

/// What went wrong, for callers that map errors to their own kinds (the Python module does).
enum class ErrorKind {
  FileNotFound,        ///< the model or calibration file does not exist or cannot be opened
  UnsupportedVersion,  ///< a file of another format, or written by a newer ToF Workbench
  BadFile,             ///< a file that exists but is broken (truncated, edited, wrong fields)
  BadInput,            ///< arrays of the wrong size or layout, a calibration that does not fit
  MissingInput,        ///< the model reads an input the frame does not have (colour)
  Internal,
};

/// Every failure of the runtime; what() says what was wrong and where (file, field, size).
class TOF_RUNTIME_API Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

/// A pinhole camera with OpenCV's distortion model (pixel centres at integer coordinates).
struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 8> distortion{};  ///< k1 k2 p1 p2 k3 k4 k5 k6, OpenCV's order
};

/// The rig: the ToF camera, the colour cameras with their poses, the depth correction. The same
/// content as a recording's calibration.json (format "tofworkbench.rig").
class TOF_RUNTIME_API Calibration {
 public:
  /// A rig of the ToF camera alone (for depth-only models, or colour already on the depth grid).
  explicit Calibration(const CameraIntrinsics& tof);
  /// Reads a calibration file; Error (FileNotFound, UnsupportedVersion, BadFile) naming it.
  static Calibration load(const std::string& path);
  ~Calibration();
  Calibration(const Calibration&);
  Calibration& operator=(const Calibration&);
  Calibration(Calibration&&) noexcept;
  Calibration& operator=(Calibration&&) noexcept;

  /// Adds a colour camera. `rotation` (row-major) and `translation` (metres) map a point from the
  /// ToF camera's frame into the colour camera's: x_colour = R x_tof + t.
  void addColourCamera(const CameraIntrinsics& camera, const std::array<double, 9>& rotation,
                       const std::array<double, 3>& translation);
  /// c0 + c1 z + c2 z^2 ... (metres) subtracted from every measured depth z; empty: none.
  void setDepthCorrection(const std::vector<double>& coefficients);

  CameraIntrinsics tofCamera() const;
  int colourCameraCount() const;
  CameraIntrinsics colourCamera(int index) const;

  struct Impl;  // the engine's rig (runtime/src/engine.h)

 private:
  friend class Model;
  explicit Calibration(std::unique_ptr<Impl> impl);
  const Impl& impl() const { return *impl_; }
  std::unique_ptr<Impl> impl_;
};

/// A read-only view of an image the caller owns; nothing is copied until predict().
template <class T>
struct ImageView {
  const T* data = nullptr;
  int width = 0, height = 0;
  std::ptrdiff_t rowStride = 0;  ///< bytes from one row to the next; 0: rows packed
  bool empty() const { return data == nullptr; }
};

enum class ColourOrder { Bgr, Rgb };

struct FrameInput {
  /// Depth along the optical axis in metres on the ToF grid, as the sensor measured it (the
  /// calibration's depth correction is applied here). NaN or 0 = invalid. Required.
  ImageView<float> depth;
  /// Amplitude in sensor units on the ToF grid; optional (no amplitude filter without it).
  ImageView<std::uint16_t> amplitude;
  /// 8-bit, 3 interleaved channels: the image of the colour camera the model reads
  /// (Model::colourCamera()), or one registered onto the depth grid when the calibration has no
  /// colour camera. Needed when Model::needsColour().
  ImageView<std::uint8_t> colour;
  ColourOrder colourOrder = ColourOrder::Bgr;
};

/// Per pixel of the ToF grid, row-major (index y * width + x).
struct Prediction {
  int width = 0, height = 0, classCount = 0;
  std::vector<std::uint16_t> labels;  ///< class ids (Model::classes()[c].id); 0 where depth is invalid
  std::vector<float> posteriors;      ///< width * height * classCount; channel c = classes()[c]; 0 where label is 0
  std::vector<float> entropy;         ///< bits of the posterior; NaN where label is 0
  int classifiedPixels = 0;           ///< pixels the forest evaluated (the subsampling grid's valid ones)
};

struct ClassInfo {
  int id = 0;
  std::string name;
  std::uint8_t red = 0, green = 0, blue = 0;
};

/// A trained per-pixel forest, read once. predict() may run from several threads at once.
class TOF_RUNTIME_API Model {
 public:
  /// Error (FileNotFound, UnsupportedVersion naming both versions, BadFile) naming the file.
  explicit Model(const std::string& path);
  ~Model();
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  /// Output channel order of the posteriors.
  const std::vector<ClassInfo>& classes() const;
  /// Whether the trees read colour (texture features), and from which camera of the rig.
  bool needsColour() const;
  int colourCamera() const;
  /// Whether preprocessing filters by amplitude (without an amplitude image it does not).
  bool usesAmplitude() const;
  /// The feature groups the trees read, e.g. {"texture", "shape", "fpfh"}.
  std::vector<std::string> featureKinds() const;

  /// Labels, posteriors and entropy of the frame. Error (BadInput: sizes that do not match the
  /// calibration; MissingInput: colour the model needs) before any work.
  Prediction predict(const FrameInput& frame, const Calibration& calibration) const;

  /// Worker threads predict() uses: 0 (the default) all cores, else at most this many. The
  /// numbers do not depend on it.
  void setThreadLimit(int threads);
  int threadLimit() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The newest .tofforest format version this runtime reads, and the library's version.
TOF_RUNTIME_API int modelFormatVersion();
TOF_RUNTIME_API const char* version();

}  // namespace tof::runtime

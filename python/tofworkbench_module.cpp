// The Python module tofworkbench: the runtime library (tof/runtime.hpp) over NumPy arrays.
//   m = tofworkbench.Model("m.tofforest", calibration="recording/calibration.json")
//   out = m.predict(depth, colour=None, amplitude=None)   # dict: labels, posteriors, entropy
// Arrays are checked here (dtype, shape: ValueError naming the expected one) before the GIL is
// released; the runtime's errors arrive as Python exceptions with its message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <tof/runtime.hpp>
#include <utility>
#include <vector>

namespace py = pybind11;
namespace rt = tof::runtime;

namespace {

PyObject* tofError = nullptr;
PyObject* unsupportedVersionError = nullptr;

std::string shapeText(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

std::string describe(const py::array& a) {
  return std::string(py::str(a.dtype())) + " array of shape " + shapeText(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
}

/// `value` as a C-contiguous array of T with exactly `shape`, or ValueError naming what was expected.
template <class T>
py::array_t<T, py::array::c_style> checked(const py::handle& value, const char* name, const std::vector<py::ssize_t>& shape,
                                           const char* dtype, const char* meaning) {
  const std::string expected = std::string(name) + " must be a " + dtype + " array of shape " + shapeText(shape) + " (" + meaning + ")";
  if (!py::isinstance<py::array>(value)) throw py::value_error(expected + "; got " + std::string(py::str(py::type::of(value).attr("__name__"))));
  const py::array a = py::reinterpret_borrow<py::array>(value);
  bool ok = a.dtype().is(py::dtype::of<T>()) && a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (size_t i = 0; ok && i < shape.size(); ++i) ok = a.shape(static_cast<py::ssize_t>(i)) == shape[i];
  if (!ok) throw py::value_error(expected + "; got a " + describe(a));
  return py::array_t<T, py::array::c_style>::ensure(a);  // a copy only if it is not C-contiguous
}

/// Moves a vector into a NumPy array that owns it (no copy).
template <class T>
py::array_t<T> owning(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, heap->data(), owner);
}

rt::CameraIntrinsics intrinsics(int width, int height, double fx, double fy, double cx, double cy,
                                const std::vector<double>& distortion) {
  if (distortion.size() > 8) throw py::value_error("distortion takes at most 8 coefficients (k1 k2 p1 p2 k3 k4 k5 k6)");
  rt::CameraIntrinsics c;
  c.width = width, c.height = height, c.fx = fx, c.fy = fy, c.cx = cx, c.cy = cy;
  for (size_t i = 0; i < distortion.size(); ++i) c.distortion[i] = distortion[i];
  return c;
}

rt::Calibration calibrationFrom(const py::object& value) {
  if (py::isinstance<rt::Calibration>(value)) return value.cast<rt::Calibration>();
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"))
    return rt::Calibration::load(py::str(py::module_::import("os").attr("fspath")(value)));
  throw py::type_error("calibration must be a tofworkbench.Calibration or the path of a calibration.json");
}

/// A model and the calibration its frames come with.
struct PyModel {
  std::shared_ptr<rt::Model> model;
  std::shared_ptr<const rt::Calibration> calibration;
  std::string path;

  PyModel(const py::object& path_, const py::object& calibration_) {
    path = py::str(py::module_::import("os").attr("fspath")(path_));
    model = std::make_shared<rt::Model>(path);
    if (!calibration_.is_none()) calibration = std::make_shared<rt::Calibration>(calibrationFrom(calibration_));
  }

  py::dict predict(const py::object& depth, const py::object& colour, const py::object& amplitude,
                   const py::object& calibration_, const std::string& colourOrder) {
    std::shared_ptr<const rt::Calibration> rig = calibration;
    if (!calibration_.is_none()) rig = std::make_shared<rt::Calibration>(calibrationFrom(calibration_));
    if (!rig)
      throw py::value_error("no calibration: pass calibration= (a tofworkbench.Calibration or the recording's calibration.json) "
                            "to Model() or predict()");
    if (colourOrder != "rgb" && colourOrder != "bgr") throw py::value_error("colour_order must be 'rgb' or 'bgr', not '" + colourOrder + "'");
    const rt::CameraIntrinsics tof = rig->tofCamera();
    const std::vector<py::ssize_t> grid{tof.height, tof.width};
    const auto d = checked<float>(depth, "depth", grid, "float32", "height x width of the ToF camera, metres, NaN or 0 = invalid");
    rt::FrameInput in;
    in.depth = {d.data(), tof.width, tof.height, 0};
    py::array_t<std::uint16_t, py::array::c_style> a;
    if (!amplitude.is_none()) {
      a = checked<std::uint16_t>(amplitude, "amplitude", grid, "uint16", "height x width of the ToF camera");
      in.amplitude = {a.data(), tof.width, tof.height, 0};
    }
    py::array_t<std::uint8_t, py::array::c_style> c;
    if (!colour.is_none()) {
      const int cam = model->colourCamera();
      const rt::CameraIntrinsics k = cam < rig->colourCameraCount() ? rig->colourCamera(cam) : tof;
      const std::string what = cam < rig->colourCameraCount() ? "height x width x 3 of colour camera " + std::to_string(cam) + ", " + colourOrder
                                                              : "height x width x 3, registered onto the ToF grid, " + colourOrder;
      c = checked<std::uint8_t>(colour, "colour", {k.height, k.width, 3}, "uint8", what.c_str());
      in.colour = {c.data(), k.width, k.height, 0};
      in.colourOrder = colourOrder == "rgb" ? rt::ColourOrder::Rgb : rt::ColourOrder::Bgr;
    }
    rt::Prediction p;
    {
      py::gil_scoped_release released;  // the arrays stay referenced by d, a, c
      p = model->predict(in, *rig);
    }
    const py::ssize_t H = p.height, W = p.width, C = p.classCount;
    py::dict out;
    out["labels"] = owning(std::move(p.labels), {H, W});
    out["posteriors"] = owning(std::move(p.posteriors), {H, W, C});
    out["entropy"] = owning(std::move(p.entropy), {H, W});
    return out;
  }

  py::list classes() const {
    py::list l;
    for (const rt::ClassInfo& c : model->classes()) {
      py::dict d;
      d["id"] = c.id, d["name"] = c.name, d["colour"] = py::make_tuple(c.red, c.green, c.blue);
      l.append(d);
    }
    return l;
  }
};

}  // namespace

PYBIND11_MODULE(tofworkbench, m) {
  m.doc() = "ToF Workbench runtime: apply a trained .tofforest model to depth (+ amplitude, + colour) frames as NumPy "
            "arrays, with the numbers tofcli predict writes. See docs/runtime.md.";
  m.attr("__version__") = rt::version();
  m.attr("MODEL_FORMAT_VERSION") = rt::modelFormatVersion();

  static py::exception<rt::Error> error(m, "Error", PyExc_RuntimeError);
  tofError = error.ptr();
  static py::exception<rt::Error> unsupported(m, "UnsupportedVersionError", tofError);
  unsupportedVersionError = unsupported.ptr();
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const rt::Error& x) {
      switch (x.kind()) {
        case rt::ErrorKind::FileNotFound: PyErr_SetString(PyExc_FileNotFoundError, x.what()); return;
        case rt::ErrorKind::BadInput:
        case rt::ErrorKind::MissingInput: PyErr_SetString(PyExc_ValueError, x.what()); return;
        case rt::ErrorKind::UnsupportedVersion: PyErr_SetString(unsupportedVersionError, x.what()); return;
        default: PyErr_SetString(tofError, x.what()); return;
      }
    }
  });

  py::class_<rt::Calibration>(m, "Calibration",
                              "The rig: ToF camera, colour cameras with their poses (x_colour = R x_tof + t), depth correction.")
      .def(py::init([](int width, int height, double fx, double fy, double cx, double cy, const std::vector<double>& distortion) {
             return rt::Calibration(intrinsics(width, height, fx, fy, cx, cy, distortion));
           }),
           py::arg("width"), py::arg("height"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
           py::arg("distortion") = std::vector<double>{}, "The ToF camera alone (OpenCV intrinsics and distortion order).")
      .def_static("load", [](const py::object& path) { return calibrationFrom(path); }, py::arg("path"),
                  "Reads a calibration file (a recording's calibration.json, or tofcli calibrate's output).")
      .def(
          "add_colour_camera",
          [](rt::Calibration& c, int width, int height, double fx, double fy, double cx, double cy, const std::array<double, 9>& rotation,
             const std::array<double, 3>& translation, const std::vector<double>& distortion) {
            c.addColourCamera(intrinsics(width, height, fx, fy, cx, cy, distortion), rotation, translation);
          },
          py::arg("width"), py::arg("height"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("rotation"),
          py::arg("translation"), py::arg("distortion") = std::vector<double>{},
          "rotation: 9 numbers, row-major; translation: 3, metres.")
      .def_property_readonly("tof_size", [](const rt::Calibration& c) { return py::make_tuple(c.tofCamera().height, c.tofCamera().width); },
                             "(height, width) of the ToF camera: the shape depth and amplitude must have.")
      .def_property_readonly("colour_camera_count", &rt::Calibration::colourCameraCount)
      .def("colour_size", [](const rt::Calibration& c, int k) { return py::make_tuple(c.colourCamera(k).height, c.colourCamera(k).width); },
           py::arg("index"), "(height, width) of colour camera `index`.");

  py::class_<PyModel>(m, "Model", "A trained per-pixel forest (.tofforest), read once; predict() releases the GIL.")
      .def(py::init<const py::object&, const py::object&>(), py::arg("path"), py::arg("calibration") = py::none(),
           "calibration: a Calibration or the path of a calibration.json; needed by predict() here or there.")
      .def("predict", &PyModel::predict, py::arg("depth"), py::arg("colour") = py::none(), py::arg("amplitude") = py::none(),
           py::kw_only(), py::arg("calibration") = py::none(), py::arg("colour_order") = "rgb",
           "Returns a dict: 'labels' uint16 (H, W) class ids (0 = no valid depth), 'posteriors' float32 (H, W, C) in the "
           "order of .classes, 'entropy' float32 (H, W) bits (NaN where the label is 0).")
      .def_property_readonly("classes", &PyModel::classes, "[{'id', 'name', 'colour': (r, g, b)}] in posterior channel order")
      .def_property_readonly("needs_colour", [](const PyModel& p) { return p.model->needsColour(); })
      .def_property_readonly("colour_camera", [](const PyModel& p) { return p.model->colourCamera(); })
      .def_property_readonly("uses_amplitude", [](const PyModel& p) { return p.model->usesAmplitude(); })
      .def_property_readonly("feature_kinds", [](const PyModel& p) { return p.model->featureKinds(); })
      .def_property_readonly("path", [](const PyModel& p) { return p.path; })
      .def_property(
          "threads", [](const PyModel& p) { return p.model->threadLimit(); },
          [](PyModel& p, int n) { p.model->setThreadLimit(n); }, "Worker threads predict() uses: 0 (default) all cores")
      .def("__repr__",
           [](const PyModel& p) {
             std::string names, kinds;
             for (const rt::ClassInfo& c : p.model->classes()) names += (names.empty() ? "" : ", ") + c.name;
             for (const std::string& k : p.model->featureKinds()) kinds += (kinds.empty() ? "" : ", ") + k;
             return "<tofworkbench.Model '" + p.path + "': classes " + names + "; features " + kinds + ">";
           })
      .def_property(
          "calibration", [](const PyModel& p) { return p.calibration ? py::cast(*p.calibration) : py::none(); },
          [](PyModel& p, const py::object& c) {
            p.calibration = c.is_none() ? nullptr : std::make_shared<rt::Calibration>(calibrationFrom(c));
          });
}

"""The runtime's C interface (tof/runtime.h) from another language with no compiler: Python's
ctypes on libtof_runtime.so ($TOF_RUNTIME_LIBRARY), as a binding for ctypes, cffi or Rust would
use it. Same numbers as tofcli predict; errors as strings."""
import ctypes
import os

import numpy as np
import pytest

DATA = os.environ.get("TOF_RUNTIME_DATA", "runtime-data")
LIBRARY = os.environ.get("TOF_RUNTIME_LIBRARY")


class Frame(ctypes.Structure):
    _fields_ = [("depth", ctypes.c_void_p), ("amplitude", ctypes.c_void_p), ("width", ctypes.c_int),
                ("height", ctypes.c_int), ("colour", ctypes.c_void_p), ("colour_width", ctypes.c_int),
                ("colour_height", ctypes.c_int), ("colour_rgb", ctypes.c_int)]


@pytest.fixture(scope="module")
def lib():
    if not LIBRARY:
        pytest.skip("TOF_RUNTIME_LIBRARY not set")
    lib = ctypes.CDLL(LIBRARY)
    lib.tof_last_error.restype = ctypes.c_char_p
    lib.tof_model_open.restype = ctypes.c_void_p
    lib.tof_model_open.argtypes = [ctypes.c_char_p]
    lib.tof_model_close.argtypes = [ctypes.c_void_p]
    lib.tof_calibration_load.restype = ctypes.c_void_p
    lib.tof_calibration_load.argtypes = [ctypes.c_char_p]
    lib.tof_calibration_free.argtypes = [ctypes.c_void_p]
    lib.tof_predict.restype = ctypes.c_void_p
    lib.tof_predict.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.POINTER(Frame)]
    lib.tof_prediction_free.argtypes = [ctypes.c_void_p]
    lib.tof_prediction_labels.restype = ctypes.POINTER(ctypes.c_uint16)
    lib.tof_prediction_labels.argtypes = [ctypes.c_void_p]
    lib.tof_prediction_class_count.argtypes = [ctypes.c_void_p]
    return lib


def test_predict_through_the_c_interface(lib):
    model = lib.tof_model_open(os.path.join(DATA, "colour.tofforest").encode())
    rig = lib.tof_calibration_load(os.path.join(DATA, "rec", "calibration.json").encode())
    assert model and rig, lib.tof_last_error()
    depth = np.load(os.path.join(DATA, "frame", "depth.npy"))
    amplitude = np.load(os.path.join(DATA, "frame", "amplitude.npy"))
    bgr = np.load(os.path.join(DATA, "frame", "colour0.npy"))
    frame = Frame(depth.ctypes.data, amplitude.ctypes.data, 176, 144, None, 0, 0, 0)
    assert not lib.tof_predict(model, rig, ctypes.byref(frame))
    assert b"features read colour" in lib.tof_last_error()
    frame.colour, frame.colour_width, frame.colour_height = bgr.ctypes.data, 640, 480
    p = lib.tof_predict(model, rig, ctypes.byref(frame))
    assert p, lib.tof_last_error()
    labels = np.ctypeslib.as_array(lib.tof_prediction_labels(p), shape=(144, 176)).copy()
    assert lib.tof_prediction_class_count(p) == 4
    lib.tof_prediction_free(p)
    assert np.array_equal(labels, np.load(os.path.join(DATA, "pred-colour", "labels.npy")))
    lib.tof_calibration_free(rig)
    lib.tof_model_close(model)


def test_newer_model_refused_with_a_message(lib):
    assert not lib.tof_model_open(os.path.join(DATA, "newer.tofforest").encode())
    assert b"version 2; this build reads up to 1" in lib.tof_last_error()
    assert lib.tof_last_error_kind() == 2  # TOF_ERROR_UNSUPPORTED_VERSION

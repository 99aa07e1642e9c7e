"""The Python module tofworkbench against tofcli predict on the demo recording's frame, and its
refusals. Run by CTest (runtime_python) with Debian's /usr/bin/python3 -m pytest; the data come
from tests/runtime/make_runtime_data.sh in $TOF_RUNTIME_DATA."""
import os
import threading
import time

import numpy as np
import pytest

import tofworkbench

DATA = os.environ.get("TOF_RUNTIME_DATA", "runtime-data")
CALIBRATION = os.path.join(DATA, "rec", "calibration.json")


def load(*parts):
    return np.load(os.path.join(DATA, *parts))


@pytest.fixture(scope="module")
def frame():
    return {
        "depth": load("frame", "depth.npy"),
        "amplitude": load("frame", "amplitude.npy"),
        "bgr": load("frame", "colour0.npy"),
    }


def tofcli(model):
    d = "pred-" + model
    return load(d, "labels.npy"), load(d, "posteriors.npy"), load(d, "entropy.npy")


def assert_tofcli_numbers(out, model):
    labels, posteriors, entropy = tofcli(model)
    assert set(out) == {"labels", "posteriors", "entropy"}
    assert out["labels"].dtype == np.uint16 and out["labels"].shape == (144, 176)
    assert out["posteriors"].dtype == np.float32 and out["posteriors"].shape == posteriors.shape
    assert out["entropy"].dtype == np.float32 and out["entropy"].shape == (144, 176)
    assert np.array_equal(out["labels"], labels), "labels differ from tofcli predict"
    # Bit for bit (entropy is NaN where there is no depth: compared as bits, not values).
    assert np.array_equal(out["posteriors"].view(np.uint32), posteriors.view(np.uint32))
    assert np.array_equal(out["entropy"].view(np.uint32), entropy.view(np.uint32))


def test_colour_model_bit_equal_to_tofcli_predict(frame):
    m = tofworkbench.Model(os.path.join(DATA, "colour.tofforest"), calibration=CALIBRATION)
    assert m.needs_colour and m.colour_camera == 0
    assert [c["name"] for c in m.classes][0] == "background"
    rgb = np.ascontiguousarray(frame["bgr"][..., ::-1])
    inputs = [a.copy() for a in (frame["depth"], rgb, frame["amplitude"])]
    out = m.predict(frame["depth"], colour=rgb, amplitude=frame["amplitude"])
    assert_tofcli_numbers(out, "colour")
    for before, after in zip(inputs, (frame["depth"], rgb, frame["amplitude"])):  # the caller's arrays untouched
        assert np.array_equal(before.view(np.uint8), after.view(np.uint8))
    # BGR as OpenCV gives it, and a non-contiguous view: the same numbers.
    assert_tofcli_numbers(m.predict(frame["depth"], frame["bgr"], frame["amplitude"], colour_order="bgr"), "colour")
    assert_tofcli_numbers(m.predict(frame["depth"], frame["bgr"][..., ::-1], frame["amplitude"]), "colour")


def test_large_frame_bit_equal_to_tofcli_predict():
    d = os.path.join(DATA, "frame-large")
    m = tofworkbench.Model(os.path.join(DATA, "large.tofforest"), os.path.join(DATA, "rec-large", "calibration.json"))
    out = m.predict(np.load(os.path.join(d, "depth.npy")), np.load(os.path.join(d, "colour0.npy")),
                    np.load(os.path.join(d, "amplitude.npy")), colour_order="bgr")
    labels, posteriors, entropy = tofcli("large")
    assert out["labels"].shape == (480, 640)
    assert np.array_equal(out["labels"], labels)
    assert np.array_equal(out["posteriors"].view(np.uint32), posteriors.view(np.uint32))
    assert np.array_equal(out["entropy"].view(np.uint32), entropy.view(np.uint32))


def test_one_thread_and_repr(frame):
    m = tofworkbench.Model(os.path.join(DATA, "depth.tofforest"), CALIBRATION)
    m.threads = 1
    assert m.threads == 1
    assert_tofcli_numbers(m.predict(frame["depth"], amplitude=frame["amplitude"]), "depth")
    assert "classes background, " in repr(m) and "features shape, fpfh" in repr(m)


def test_depth_model_without_colour(frame):
    m = tofworkbench.Model(os.path.join(DATA, "depth.tofforest"))
    assert not m.needs_colour and "texture" not in m.feature_kinds
    cal = tofworkbench.Calibration.load(CALIBRATION)
    assert cal.tof_size == (144, 176) and cal.colour_camera_count == 2
    assert_tofcli_numbers(m.predict(frame["depth"], amplitude=frame["amplitude"], calibration=cal), "depth")


def test_class_order_is_the_posterior_channel_order():
    import json
    m = tofworkbench.Model(os.path.join(DATA, "colour.tofforest"))
    channels = json.load(open(os.path.join(DATA, "pred-colour", "classes.json")))["posteriorChannels"]
    assert [(c["id"], c["name"]) for c in m.classes] == [(c["id"], c["name"]) for c in channels]


def test_newer_model_version_is_refused_naming_both_versions():
    with pytest.raises(tofworkbench.UnsupportedVersionError) as e:
        tofworkbench.Model(os.path.join(DATA, "newer.tofforest"))
    assert "version 2; this build reads up to 1" in str(e.value)
    assert "newer.tofforest" in str(e.value)
    assert isinstance(e.value, tofworkbench.Error) and isinstance(e.value, RuntimeError)
    assert tofworkbench.MODEL_FORMAT_VERSION == 1


def test_missing_model_file():
    with pytest.raises(FileNotFoundError, match="no-such.tofforest"):
        tofworkbench.Model(os.path.join(DATA, "no-such.tofforest"))


@pytest.mark.parametrize("name,bad,expected", [
    ("depth", lambda f: f["depth"].astype(np.float64), r"depth must be a float32 array of shape \(144, 176\)"),
    ("depth", lambda f: f["depth"][:100], r"depth must be a float32 array of shape \(144, 176\).*got a float32 array of shape \(100, 176\)"),
    ("depth", lambda f: f["depth"].tolist(), r"depth must be a float32 array of shape \(144, 176\).*got list"),
    ("amplitude", lambda f: f["amplitude"].astype(np.int32), r"amplitude must be a uint16 array of shape \(144, 176\)"),
    ("colour", lambda f: f["bgr"][:, :, 0], r"colour must be a uint8 array of shape \(480, 640, 3\).*got a uint8 array of shape \(480, 640\)"),
    ("colour", lambda f: f["bgr"].astype(np.float32), r"colour must be a uint8 array of shape \(480, 640, 3\)"),
])
def test_wrong_shape_or_dtype_is_a_value_error_naming_the_expected_shape(frame, name, bad, expected):
    m = tofworkbench.Model(os.path.join(DATA, "colour.tofforest"), calibration=CALIBRATION)
    args = {"depth": frame["depth"], "colour": frame["bgr"], "amplitude": frame["amplitude"]}
    args[name] = bad(frame)
    with pytest.raises(ValueError, match=expected):
        m.predict(args["depth"], colour=args["colour"], amplitude=args["amplitude"])


def test_colour_model_given_no_colour(frame):
    m = tofworkbench.Model(os.path.join(DATA, "colour.tofforest"), calibration=CALIBRATION)
    with pytest.raises(ValueError, match=r"features read colour .* no colour image; pass the image of colour camera 0 \(640x480"):
        m.predict(frame["depth"], amplitude=frame["amplitude"])


def test_no_calibration(frame):
    m = tofworkbench.Model(os.path.join(DATA, "depth.tofforest"))
    with pytest.raises(ValueError, match="no calibration"):
        m.predict(frame["depth"])


def test_predict_releases_the_gil(frame):
    """While predict runs in one thread, Python code runs in another. With the GIL held no main-
    thread tick could fall in the middle half of a call (only next to its ends, where the worker
    may be between bytecodes)."""
    m = tofworkbench.Model(os.path.join(DATA, "colour.tofforest"), calibration=CALIBRATION)
    calls, ticks, done = [], [], threading.Event()

    def work():
        for _ in range(5):
            t0 = time.perf_counter()
            m.predict(frame["depth"], frame["bgr"], frame["amplitude"], colour_order="bgr")
            calls.append((t0, time.perf_counter()))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.0005)
    t.join()
    inside = sum(1 for a, b in calls for x in ticks if a + (b - a) / 4 < x < b - (b - a) / 4)
    assert inside > 0, "no Python code ran during predict: the GIL was held"

"""render, track and calibrate against `aerofit render`, `aerofit track` and
`aerofit calibrate`; frames as numpy arrays."""
import json

import numpy as np
import pytest

import aerofit
from conftest import EXAMPLES, PAPER, cli_json, run_cli

pytestmark = pytest.mark.skipif(not aerofit.has_vision, reason="built without vision")
CAMERA = EXAMPLES / "side_camera.json"


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    d = tmp_path_factory.mktemp("clip")
    r = run_cli("render", PAPER / "F1.json", "--camera", CAMERA, "--out", "cli.avi",
                "--truth", "cli_truth.json", cwd=d)
    assert r.code == 0, r.stderr
    return d


def test_render_to_a_file_equals_the_command_line(clip):
    truth = aerofit.render(str(PAPER / "F1.json"), str(CAMERA), str(clip / "py.avi"),
                           truth=str(clip / "py_truth.json"))
    cli = json.loads((clip / "cli_truth.json").read_text())
    assert {k: v for k, v in truth.items() if k != "video"} == \
        {k: v for k, v in cli.items() if k != "video"}
    assert json.loads((clip / "py_truth.json").read_text()) == truth
    assert (clip / "py.avi").read_bytes() == (clip / "cli.avi").read_bytes()


def test_track_of_a_file_equals_the_command_line(clip):
    cli = cli_json("track", "cli.avi", "--camera", CAMERA, "--out", "track.json", cwd=clip)
    t = aerofit.track(str(clip / "cli.avi"), camera=str(CAMERA))
    d = t.to_dict()
    assert d["video"] == str(clip / "cli.avi") and cli["video"] == "cli.avi"
    d["video"] = cli["video"]
    assert d == cli
    assert len(t) == len(cli["frames"]) and t.count("detected") == 30
    # The file rounds pixels and sigmas to 1e-4 px; the arrays are unrounded.
    np.testing.assert_allclose(t.uv, [f["uv"] for f in cli["frames"]], rtol=0, atol=5.1e-5)
    np.testing.assert_allclose(t.sigma_px, [f["sigma_px"] for f in cli["frames"]], rtol=0,
                               atol=5.1e-5)
    assert t.status[0] == cli["frames"][0]["status"]


def half_size_camera():
    """The side camera at 640x360 (the same view): a quicker clip."""
    cam = json.loads(CAMERA.read_text())
    cam["image_size"] = [640, 360]
    cam["K"] = [[500, 0, 319.5], [0, 500, 179.5], [0, 0, 1]]
    return cam


def test_track_of_numpy_frames_follows_the_truth():
    frames, truth = aerofit.render(PAPER / "F1.json", half_size_camera(), exposure=0)
    assert frames.shape == (30, 360, 640, 3) and frames.dtype == np.uint8
    assert frames.base is not None and not isinstance(frames.base, np.ndarray)
    t = aerofit.track(frames, fps=truth["fps"], camera=half_size_camera())
    assert t.count("detected") >= 28 and t.to_dict()["video"] == "<frames>"
    true_uv = np.array([f["uv"] for f in truth["frames"]])
    ok = np.array([s == "detected" for s in t.status])
    assert np.abs(t.uv[ok] - true_uv[t.frame[ok]]).max() < 1.0
    # A list of frames in RGB: the same track.
    t2 = aerofit.track([f[:, :, ::-1] for f in frames], fps=truth["fps"], rgb=True)
    assert np.array_equal(t2.uv, t.uv, equal_nan=True)
    with pytest.raises(aerofit.InputError, match="the camera is 640x360"):
        aerofit.track(frames[:, :200], fps=30, camera=half_size_camera())


def test_calibrate_equals_the_command_line(tmp_path):
    points = EXAMPLES / "side_points.json"
    cli = cli_json("calibrate", "--points", points, "--intrinsics", CAMERA, "--out", "c.json",
                   cwd=tmp_path)
    assert aerofit.calibrate(points=str(points), intrinsics=str(CAMERA)) == cli
    cli = cli_json("calibrate", "--plane", points, "--size", "1280x720", "--distance", "10",
                   "--out", "p.json", cwd=tmp_path)
    assert aerofit.calibrate(plane=points, size="1280x720", distance=10) == cli
    # A camera dict from calibrate is a camera for render and track.
    cam = aerofit.calibrate(points=str(points), intrinsics=str(CAMERA))
    frames, truth = aerofit.render(PAPER / "F1.json", cam, fps=5, exposure=0)
    assert frames.shape == (len(truth["frames"]), 720, 1280, 3) and len(truth["frames"]) > 3
    with pytest.raises(aerofit.InputError, match="--size 320x180: the camera"):
        aerofit.render(PAPER / "F1.json", cam, size="320x180")


def test_calibrate_from_a_balls_track_equals_the_command_line(tmp_path, monkeypatch):
    frames, truth = aerofit.render(EXAMPLES / "basketball_throw.json", half_size_camera(),
                                   exposure=0, fps=30)
    track = aerofit.track(frames, fps=30)
    (tmp_path / "track.json").write_text(json.dumps(track.to_dict()))
    cli = cli_json("calibrate", "--track", "track.json", "--diameter", "0.2434", "--out",
                   "cam.json", cwd=tmp_path)
    monkeypatch.chdir(tmp_path)
    cam = aerofit.calibrate(track="track.json", diameter=0.2434)
    assert cam == cli
    assert cam["_calibration"]["entries"]["focal"]["value"] == pytest.approx(500, rel=0.2)
    # The Track itself, unrounded (the file has pixels to 1e-4 px): the same
    # camera to a few digits, the track named "<track>".
    from_object = aerofit.calibrate(track=track, diameter=0.2434)
    assert from_object["_calibration"]["track"] == "<track>"
    # The focal is weakly determined here (sigma about 99 px on 500): the
    # solve stops once its steps are worth < 0.02 chi2 (about 0.1 sigma), so
    # the file's rounding may move it by a fraction of its sigma (1.2 px,
    # 0.013 sigma, measured with the tracker's search windows).
    focal_sigma = np.sqrt(cli["_calibration"]["covariance"]["matrix"][0][0])
    assert abs(from_object["K"][0][0] - cli["K"][0][0]) < 0.05 * focal_sigma
    np.testing.assert_allclose(np.array(from_object["K"])[:, 1:], np.array(cli["K"])[:, 1:],
                               rtol=1e-4, atol=0.05 * focal_sigma)
    # The camera's distance likewise (sigma about 2 m; 0.025 m, 0.012 sigma).
    distance_sigma = np.sqrt(cli["_calibration"]["covariance"]["matrix"][1][1])
    np.testing.assert_allclose(from_object["t"], cli["t"], rtol=0, atol=0.05 * distance_sigma)
    r = run_cli("calibrate", "--track", "track.json", "--out", "bad.json", cwd=tmp_path)
    with pytest.raises(aerofit.InputError) as e:
        aerofit.calibrate(track="track.json")
    assert r.code == 2 and r.stderr.endswith("aerofit: error: " + str(e.value) + "\n")
    with pytest.raises(aerofit.InputError, match="calibration of its own"):
        aerofit.calibrate(str(tmp_path), track=track, diameter=0.2434)

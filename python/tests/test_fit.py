"""fit and invariance against `aerofit fit` and `aerofit invariance` on the
same files: the same reports, apart from the run times."""
import json

import numpy as np
import pytest

import aerofit
from conftest import PAPER, REAL_LAYOUT, cli_json

BALLS = PAPER / "observations" / "balls.json"


def without_times(report):
    report = dict(report)
    report.pop("seconds", None)
    report.pop("seconds_by_phase", None)
    return report


def test_balls_fit_equals_the_command_line(tmp_path):
    cli = cli_json("fit", BALLS, "--free", "cd,cm", "--out", "fit.json", cwd=tmp_path)
    r = aerofit.fit(str(BALLS), free="cd,cm")
    assert without_times(r.to_dict()) == without_times(cli)
    assert r.converged and r.names == ["surface.cd", "surface.cm"]
    assert r.values[0] == cli["families"]["surface"]["cd"]["value"]
    assert r.sigmas[1] == cli["families"]["surface"]["cm"]["sigma"]
    assert np.array_equal(r.covariance, cli["covariance"]["matrix"])
    assert np.array_equal(r.correlation, cli["covariance"]["correlation"])
    assert r.chi2 == cli["model"]["chi2"] and r.dof == cli["model"]["dof"]
    assert r.coefficients["surface"]["cd"] == (r.values[0], r.sigmas[0])
    assert "surface.cd" in r.summary and "converged" in repr(r)
    # The free list as a list, and the file as a dict: the same fit.
    d = json.loads(BALLS.read_text())
    r2 = aerofit.fit(d, free=["cd", "cm"], base_dir=BALLS.parent).to_dict()
    # Its notes name "<dict>" where the file's name its path.
    assert [n.replace("<dict>", str(BALLS)) for n in r2.pop("notes")] == cli["notes"]
    expected = without_times(cli)
    del expected["notes"]
    assert without_times(r2) == expected


def test_bootstrap_equals_the_command_line(tmp_path):
    obs = REAL_LAYOUT / "spindoe"
    d = aerofit.import_spindoe(obs)
    (tmp_path / "tt.json").write_text(json.dumps(d))
    cli = cli_json("fit", tmp_path / "tt.json", "--free", "cd", "--bootstrap", "6",
                   "--out", "fit.json", cwd=tmp_path)
    r = aerofit.fit(str(tmp_path / "tt.json"), free="cd", bootstrap=6, threads=1)
    assert without_times(r.to_dict()) == without_times(cli)
    assert cli["model"]["bootstrap"]["replicates"] == 6
    with pytest.raises(aerofit.InputError, match="bootstrap"):
        aerofit.fit(str(tmp_path / "tt.json"), free="cd", bootstrap=-1)


def test_polish_equals_the_command_line(tmp_path):
    cli = cli_json("fit", BALLS, "--free", "cd,cm,speed", "--polish", "--out", "fit.json",
                   cwd=tmp_path)
    r = aerofit.fit(str(BALLS), free="cd,cm,speed", polish=True)
    assert without_times(r.to_dict()) == without_times(cli)
    assert len(cli["polish"]["rounds"]) >= 1
    assert "polish" not in aerofit.fit(str(BALLS), free="cd,cm,speed").to_dict()


def test_robust_per_object_law_and_priors_equal_the_command_line(tmp_path, monkeypatch):
    drops = aerofit.import_tracker(REAL_LAYOUT / "tracker")
    (tmp_path / "drops.json").write_text(json.dumps(drops))
    cli = cli_json("fit", "drops.json", "--free", "cd", "--per-object", "--robust", "huber",
                   "--magnus-law", "linear", "--out", "fit.json", cwd=tmp_path)
    monkeypatch.chdir(tmp_path)
    r = aerofit.fit("drops.json", free="cd", per_object=True, robust="huber", magnus_law="linear")
    assert without_times(r.to_dict()) == without_times(cli)
    # A launch prior in the observations, as the command line reads it.
    obs = json.loads(BALLS.read_text())
    for f in obs["flights"]:
        f["scenario"] = str(BALLS.parent / f["scenario"])
    obs["flights"][1]["free_launch"] = ["speed"]
    obs["flights"][1]["priors"] = {"speed": {"value": 16.0, "sigma": 0.5}}
    (tmp_path / "prior.json").write_text(json.dumps(obs))
    cli = cli_json("fit", "prior.json", "--free", "cd,cm", "--out", "fit2.json", cwd=tmp_path)
    r = aerofit.fit("prior.json", free="cd,cm")
    assert without_times(r.to_dict()) == without_times(cli)
    assert "T1.speed" in r.names


def test_invariance_equals_the_command_line(tmp_path):
    cli = cli_json("invariance", BALLS, "--out", "inv.json", cwd=tmp_path)
    r = aerofit.invariance(str(BALLS))
    d = r.to_dict()

    # Run times appear inside the nested fits too: compare without them.
    assert drop_times(d) == drop_times(cli)
    assert r.verdict == cli["verdict"]
    assert r.likelihood_ratio["dof"] == 4 and r.likelihood_ratio["p_value"] < 1e-20
    assert isinstance(r.shared, aerofit.FitResult) and r.shared.converged
    assert r.objects == cli["objects"] and set(r.objects) == {"rugby", "soccer", "tennis"}


def drop_times(value):
    if isinstance(value, dict):
        return {k: drop_times(v) for k, v in value.items()
                if k not in ("seconds", "seconds_by_phase")}
    if isinstance(value, list):
        return [drop_times(v) for v in value]
    return value


def test_several_sources_are_several_files(tmp_path):
    a = json.loads(BALLS.read_text())
    for f in a["flights"]:
        f["scenario"] = str(BALLS.parent / f["scenario"])
    b = dict(a, flights=a["flights"][2:])
    a["flights"] = a["flights"][:2]
    (tmp_path / "a.json").write_text(json.dumps(a))
    (tmp_path / "b.json").write_text(json.dumps(b))
    cli = cli_json("fit", "a.json", "b.json", "--free", "cd,cm", "--out", "f.json", cwd=tmp_path)
    r = aerofit.fit([str(tmp_path / "a.json"), b], free="cd,cm")
    assert drop_times(r.to_dict())["families"] == drop_times(cli)["families"]


def test_fits_on_threads_give_the_serial_results():
    from concurrent.futures import ThreadPoolExecutor
    laws = ["paper", "linear", "paper", "linear"]

    def one(law):
        return drop_times(aerofit.fit(str(BALLS), free="cd,cm", magnus_law=law).to_dict())
    serial = [one(law) for law in laws]
    with ThreadPoolExecutor(4) as pool:
        assert list(pool.map(one, laws)) == serial

"""IMU-log / track readers and analyses against `fgc analyse attitude|track|trials`."""
import json
import math

import numpy as np
import pytest

import fgc
from conftest import DATA, assert_close

DEG = math.pi / 180.0
IMU = DATA / "samples" / "imu" / "XYZ_forwardNew_2.csv"
TRACK = DATA / "samples" / "dltdv" / "data_10xypts.csv"


def test_read_imu_log():
    log = fgc.read_imu_log(str(IMU))
    n = log["time_s"].shape[0]
    assert n > 1000 and log["angle_rad"].shape == (n, 3) and log["gyro_rad_s"].shape == (n, 3)
    assert np.all(np.diff(log["time_s"]) > 0)


def test_attitude_equals_cli(cli, tmp_path):
    cli("analyse", "attitude", "--fgc", IMU, "--out", tmp_path / "a", "--no-plot")
    expected = json.loads((tmp_path / "a" / "attitude.json").read_text())["files"][IMU.name]
    got = fgc.analyse_attitude(str(IMU))
    for key in ("onset_s", "end_s", "period_s", "cycles", "end_reason", "period_detected",
                "acf_peak", "warnings"):
        assert_close(got[key], expected[key], path=key)
    assert_close(got["rest_rad"], np.array(expected["rest_deg"]) * DEG)
    assert_close(got["yaw_drift_rad_s"] / DEG * 60.0, expected["yaw_drift_deg_per_min"])
    for ax in ("roll", "pitch", "yaw"):
        for k in ("mean_max", "mean_min", "mean_p2p"):
            assert_close(got["axes"][ax][k + "_rad"] / DEG, expected[ax][k + "_deg"], path=ax + k)
    cycles = expected["per_cycle"]
    assert_close(got["cycle_start_s"], [c["start_s"] for c in cycles])
    assert_close(got["cycle_max_rad"] / DEG, [c["max_deg"] for c in cycles])
    assert_close(got["cycle_min_rad"] / DEG, [c["min_deg"] for c in cycles])
    assert got["log"] == expected["log"]
    n = got["time_s"].shape[0]
    assert got["zeroed_rad"].shape == (n, 3) and got["cycle"].max() == got["cycles"] - 1


def test_attitude_options_equal_cli_flags(cli, tmp_path):
    cli("analyse", "attitude", "--fgc", IMU, "--out", tmp_path / "a", "--no-plot",
        "--period", "8.04", "--rate-hz", "50")
    expected = json.loads((tmp_path / "a" / "attitude.json").read_text())["files"][IMU.name]
    got = fgc.analyse_attitude(str(IMU), fgc.AttitudeOptions(period_s=8.04, sample_rate_hz=50))
    assert_close(got["onset_s"], expected["onset_s"])
    assert_close(got["axes"]["roll"]["mean_p2p_rad"] / DEG, expected["roll"]["mean_p2p_deg"])


def test_bad_imu_log_message_equals_cli(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b,c\n1,2,3\n")
    expected = cli.error("analyse", "attitude", "--fgc", bad, "--out", tmp_path / "o",
                         "--no-plot")
    with pytest.raises(fgc.Error) as e:
        fgc.analyse_attitude(str(bad))
    assert str(e.value) == expected
    with pytest.raises(fgc.Error) as e:
        fgc.read_imu_log(str(bad))
    assert str(e.value) == expected


def test_track_equals_cli(cli, tmp_path):
    cli("analyse", "track", "--fgc", TRACK, "--fps", "60", "--out", tmp_path / "t", "--no-plot")
    expected = json.loads((tmp_path / "t" / "track.json").read_text())["files"][TRACK.name]
    got = fgc.analyse_track(str(TRACK), fgc.TrackReadOptions(fps=60))
    assert_close(got["speed_m_s"] * 1e3, expected["speed_mm_s"])
    assert_close(got["vertical_spread_m"] * 1e3, expected["vertical_spread_mm"])
    assert_close(got["vertical_p2p_m"] * 1e3, expected["vertical_p2p_mm"])
    for key in ("cycles", "valid_frames", "run_start_frame", "frames", "format",
                "metric_from_file", "warnings"):
        assert got[key] == expected[key], key
    assert ("-x" if got["direction"] < 0 else "+x") == expected["direction"]
    raw = fgc.read_track(str(TRACK), fgc.TrackReadOptions(fps=60))
    assert raw["time_s"].shape == raw["x_m"].shape and got["valid_frames"] <= raw["x_m"].size


def test_track_error_equals_cli(cli, tmp_path):
    expected = cli.error("analyse", "track", "--fgc", IMU, "--fps", "60", "--out",
                         tmp_path / "t", "--no-plot")
    with pytest.raises(fgc.Error) as e:
        fgc.analyse_track(str(IMU), fgc.TrackReadOptions(fps=60))
    assert str(e.value) == expected


def test_trials_equal_cli(cli, tmp_path):
    manifest = DATA / "samples" / "trials.yaml"
    expected = cli.json("analyse", "trials", "--manifest", manifest, "--out", tmp_path / "tr",
                        "--no-plot")
    got = fgc.summarise_trials(str(manifest))
    assert_close(got["fisher_p"], expected["fisher_exact_p"])
    for c in got["conditions"]:
        e = expected["conditions"][c["name"]]
        assert (c["successes"], c["trials"]) == (e["successes"], e["trials"])
        assert_close([c["wilson_low"], c["wilson_high"]], e["wilson95"])


def test_fold_attitude_runs():
    fold = fgc.fold_attitude(str(IMU), fold=fgc.PhaseFoldOptions(bins=16))
    assert isinstance(fold, dict) and fold

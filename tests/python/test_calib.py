"""Experiment files and `fgc calibrate` through the bindings."""
import json

import pytest

import fgc
from conftest import DATA, assert_close

BENCH = DATA / "experiments" / "ef1_lf_bench_virtual.yaml"
SAG = DATA / "experiments" / "ef1_sag_virtual.yaml"


def strip_timing(report):
    """Wall-clock fields are the only non-deterministic part of the report."""
    if isinstance(report, dict):
        return {k: strip_timing(v) for k, v in report.items() if "time_s" not in k}
    if isinstance(report, list):
        return [strip_timing(v) for v in report]
    return report


@pytest.fixture()
def nominal(robot, tmp_path):
    """A nominal robot 30 % stiffer than the truth (ef1.yaml): the fit has work to do."""
    r = robot.copy()
    for leg in r.leg_names:
        for i in range(r.leg(leg).num_links):
            r.leg(leg).link(i).k_x_N_per_m *= 1.3
            r.leg(leg).link(i).k_z_N_per_m *= 1.3
    path = tmp_path / "nominal.yaml"
    fgc.save_robot(r, str(path))
    return fgc.load_robot(str(path)), path


def test_load_experiment():
    ex = fgc.load_experiment(str(BENCH))
    assert ex.type == "bench" and len(ex.case_names) > 5
    assert ex.truth_robot_path.endswith("ef1.yaml")


@pytest.mark.parametrize("experiment", [BENCH, SAG])
def test_calibrate_equals_cli(cli, nominal, tmp_path, experiment):
    robot, robot_path = nominal
    out = tmp_path / "fitted_cli.yaml"
    expected = cli.json("calibrate", "--experiment", experiment, "--robot", robot_path,
                        "--out", out, "--json")
    fitted, report = fgc.calibrate(str(experiment), robot)
    assert_close(strip_timing(report), strip_timing(expected))
    assert fitted.to_yaml() == fgc.load_robot(str(out)).to_yaml()
    # An Experiment object and a robot path give the same fit.
    fitted2, _ = fgc.calibrate(fgc.load_experiment(str(experiment)), str(robot_path))
    assert fitted2.to_yaml() == fitted.to_yaml()


def test_calibrate_options_equal_cli_flags(cli, nominal, tmp_path):
    robot, robot_path = nominal
    expected = cli.json("calibrate", "--experiment", BENCH, "--robot", robot_path, "--out",
                        tmp_path / "f.yaml", "--json", "--loss", "cauchy", "--joints", "fix",
                        "--no-linear-start")
    o = fgc.IdentifyOptions(loss="cauchy", joints="fix", linear_start=False)
    _, report = fgc.calibrate(str(BENCH), robot, options=o)
    assert_close(strip_timing(report), strip_timing(expected))
    with pytest.raises(ValueError, match="loss: expected huber, cauchy or none, got 'l2'"):
        fgc.IdentifyOptions(loss="l2")


def test_calibrate_error_equals_cli(cli, nominal, tmp_path):
    robot, robot_path = nominal
    bad = tmp_path / "bad.yaml"
    bad.write_text(BENCH.read_text().replace("leg: LF", "leg: XX", 1)
                   .replace("truth_robot: ../robots/ef1.yaml", ""))
    expected = cli.error("calibrate", "--experiment", bad, "--robot", robot_path, "--out",
                         tmp_path / "f.yaml")
    with pytest.raises(fgc.Error) as e:
        fgc.calibrate(str(bad), robot)
    assert str(e.value) == expected

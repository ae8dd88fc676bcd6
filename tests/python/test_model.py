"""Robot files, leg statics and whole-robot sag against `fgc leg-solve` / `fgc sag`."""
import gc
import math

import numpy as np
import pytest

import fgc
from conftest import EF1, assert_close


def test_robot_round_trip(robot, tmp_path):
    assert robot.leg_names == ["LF", "RF", "LH", "RH"] or robot.num_legs == 4
    path = tmp_path / "copy.yaml"
    fgc.save_robot(robot, str(path))
    again = fgc.load_robot(str(path))
    assert again.to_yaml() == robot.to_yaml()
    assert fgc.parse_robot_yaml(robot.to_yaml()).to_yaml() == robot.to_yaml()


def test_edits_reach_the_robot_not_earlier_solvers(robot):
    r = robot.copy()
    r.leg("LF").link(0).k_x_N_per_m *= 2
    assert r.leg("LF").link(0).k_x_N_per_m == 2 * robot.leg("LF").link(0).k_x_N_per_m
    r.bending = "euler_bernoulli"
    assert r.bending == "euler_bernoulli" and robot.bending == "paper_atan"
    with pytest.raises(ValueError, match="expected paper_atan or euler_bernoulli"):
        r.bending = "nope"


def test_bad_robot_file_message_equals_cli(cli, tmp_path):
    text = open(EF1).read().replace("length_m: 0.060", "length_m: -0.060", 1)
    assert "-0.060" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    expected = cli.error("leg-solve", "--robot", bad, "--leg", "LF", "--target", "0,0,0")
    with pytest.raises(fgc.Error) as e:
        fgc.load_robot(str(bad))
    assert str(e.value) == expected
    assert isinstance(e.value, RuntimeError)


def test_unknown_leg_message_equals_the_library_part_of_cli(cli, robot):
    expected = cli.error("leg-solve", "--leg", "XX", "--target", "0,0,0")
    with pytest.raises(fgc.Error) as e:
        fgc.LegSolver(robot, "XX")
    assert expected == "--leg: " + str(e.value)  # the CLI names its flag first


@pytest.mark.parametrize("leg,dz,force", [("RF", 0.004, (0.3, -0.2, -2.5)), ("LH", -0.003, (0, 0, 0))])
def test_leg_solve_equals_cli(cli, robot, leg, dz, force):
    target = fgc.nominal_feet(robot)[robot.leg_index(leg)] + np.array([0.002, -0.001, dz])
    t = ",".join(repr(float(v)) for v in target)
    f = ",".join(repr(float(v)) for v in force)
    expected = cli.json("leg-solve", "--leg", leg, "--target", t, "--force", f, "--json")
    got = fgc.leg_solve(robot, leg, target, force)
    for key in ("q_cmd_rad", "q_actual_rad", "deflection_m", "foot_cmd_rigid_m",
                "foot_deflected_m", "q_rigid_rad", "dq_rad", "iterations", "converged",
                "residual_m", "status"):
        assert_close(got[key], expected[key], path=key)
    # The solver object: same numbers, warm-started on repeat, and the fast path.
    s = fgc.LegSolver(robot, leg)
    assert_close(s.solve_inverse(target, force)["q_cmd_rad"], expected["q_cmd_rad"])
    assert_close(s.q_cmd(target, force), expected["q_cmd_rad"], tol=1e-10)
    fwd = s.solve_forward(np.array(expected["q_cmd_rad"]), force)
    assert_close(fwd["body_p_foot_m"], target, tol=1e-9)


def test_solver_keeps_its_robot_alive(robot):
    s = fgc.LegSolver(fgc.load_robot(EF1), "LF")  # the temporary robot is gone after this line
    gc.collect()
    r = s.solve_inverse(fgc.nominal_feet(robot)[0])
    assert r["converged"]


def test_rigid_ik_and_fk(robot):
    q = robot.leg("LF").q_nominal_rad
    p = fgc.foot_position(robot, "LF", q)
    assert_close(fgc.rigid_ik(robot, "LF", p), q, tol=1e-9)
    with pytest.raises(fgc.Error):
        fgc.rigid_ik(robot, "LF", p + 10.0)


def test_sag_equals_cli(cli, robot):
    expected = cli.json("sag", "--nominal", "--stance", "RF,LH,RH", "--json")
    got = fgc.solve_sag(robot, stance=["RF", "LH", "RH"])
    deg = 180.0 / math.pi
    assert_close(got["rpy_rad"] * deg, [expected["roll_deg"], expected["pitch_deg"],
                                        expected["yaw_deg"]])
    assert_close(got["com_offset_m"], expected["com_offset_m"])
    assert_close(got["nominal_p_body_m"], expected["nominal_p_body_m"])
    for leg, f in expected["foot_forces_N"].items():
        assert_close(got["foot_forces_N"][robot.leg_index(leg)], f, path=leg)
    assert got["iterations"] == expected["iterations"]
    assert got["stance"] == expected["stance"]


def test_sag_error_equals_cli(cli, robot):
    expected = cli.error("sag", "--nominal", "--stance", "RF")
    with pytest.raises(fgc.Error) as e:
        fgc.solve_sag(robot, stance="RF")
    assert str(e.value) == expected


def test_options_keywords_and_validation():
    o = fgc.LegStaticsOptions(max_iterations=12)
    assert o.max_iterations == 12 and o.tolerance_m == 1e-11
    with pytest.raises(TypeError, match="unexpected keyword argument 'nope'"):
        fgc.LegStaticsOptions(nope=1)
    with pytest.raises(fgc.Error, match="max_iterations"):
        fgc.LegStaticsOptions(max_iterations=0).validate()
    assert "max_iterations=12" in repr(o)

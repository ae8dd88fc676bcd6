"""Force distribution, gait, compensation table and online compensator against the CLI."""
import gc
import json

import numpy as np
import pytest

import fgc
from conftest import EF1, assert_close


def test_distribute_equals_cli(cli, robot):
    expected = cli.json("distribute", "--nominal", "--stance", "RF,LH,RH", "--json")
    got = fgc.distribute(robot, ["RF", "LH", "RH"])
    assert_close(got, expected)
    assert got["forces"].shape == (4, 3)
    assert_close(got["forces"][robot.leg_index("RF")], expected["forces_N"]["RF"])


def test_distribute_options_equal_cli_flags(cli, robot):
    expected = cli.json("distribute", "--nominal", "--stance", "LF,RF,LH,RH", "--s", "10",
                        "--bound", "3", "--angle-deg", "90", "--json")
    o = fgc.ForceDistributionOptions(climbing_angle_rad=np.pi / 2, lower_N=[-3, -3, -3],
                                     upper_N=[3, 3, 3])
    o.set_scalar_s(10)
    assert_close(fgc.distribute(robot, None, options=o), expected)


@pytest.mark.parametrize("flags,options", [
    ([], {}),
    (["--samples-per-phase", "3", "--gait", "trot"], {"samples_per_phase": 3, "gait": "trot"}),
    (["--no-fgc"], {"enabled": False}),
])
def test_compensation_table_equals_cli(cli, robot, tmp_path, flags, options):
    out = tmp_path / "t.json"
    cli("compensate", "--format", "json", "--out", out, *flags)
    expected = json.loads(out.read_text())
    gait = fgc.Gait(robot, fgc.GaitOptions(type=options.get("gait", "ambling")))
    to = fgc.CompensationTableOptions(samples_per_phase=options.get("samples_per_phase", 1))
    to.compensator.enabled = options.get("enabled", True)
    table = fgc.build_compensation_table(robot, gait, to)
    a = table.arrays()
    assert len(table) == len(expected["samples"]) == a["t_s"].shape[0]
    for k, s in enumerate(expected["samples"]):
        assert_close(a["t_s"][k], s["t_s"])
        for i, leg in enumerate(expected["legs"]):
            e = s["legs"][leg]
            assert bool(a["stance"][k, i]) == e["stance"]
            for key in ("dq_rad", "q_rigid_rad", "q_cmd_rad", "force_N", "foot_rigid_m",
                        "foot_cmd_m"):
                assert_close(a[key][k, i], e[key], path=f"sample {k} {leg} {key}")
    # The CSV text of the same table is byte-identical to the CLI's.
    csv = tmp_path / "t.csv"
    cli("compensate", "--out", csv, *flags)
    assert table.csv() == csv.read_text()


def test_gait_matches_table_instants(robot):
    g = fgc.Gait(robot)
    assert g.period_s == 8.0 and abs(g.duty_factor - 0.8125) < 1e-15
    phases = g.phases
    assert phases[0]["start_s"] == 0.0 and phases[-1]["end_s"] == 8.0
    assert sum(g.stance(0.1)) in (3, 4)
    table = fgc.build_compensation_table(robot, g)
    assert_close(table.arrays()["t_s"], g.sampling_instants(1))
    assert g.feet(1.0).shape == (4, 3)


def test_online_compensator_equals_cli_online_replay(cli, robot, tmp_path):
    out = tmp_path / "online.json"
    cli("compensate", "--online", "--tick", "0.1", "--format", "json", "--out", out)
    expected = json.loads(out.read_text())
    g = fgc.Gait(robot)
    comp = fgc.OnlineCompensator(robot)
    for s in expected["samples"]:
        t = s["t_s"]
        summary = comp.update(g.stance(t), g.feet(t))
        assert summary.converged, summary
        for i, leg in enumerate(expected["legs"]):
            assert_close(comp.q_cmd_rad[i], s["legs"][leg]["q_cmd_rad"], path=f"{t} {leg}")
            assert_close(comp.dq_rad[i], s["legs"][leg]["dq_rad"], path=f"{t} {leg}")
            assert_close(comp.force_N[i], s["legs"][leg]["force_N"], path=f"{t} {leg}")


def test_online_compensator_owns_its_robot(robot):
    comp = fgc.OnlineCompensator(fgc.load_robot(EF1))  # temporary robot
    gc.collect()
    g = fgc.Gait(robot)
    s = comp.update_mask(g.stance_mask(2.0), g.feet(2.0))
    assert s.converged and s.balanced
    ref = fgc.OnlineCompensator(robot)
    ref.update(g.stance(2.0), g.feet(2.0))
    np.testing.assert_array_equal(comp.q_cmd_rad, ref.q_cmd_rad)
    assert comp.command("RF")["stance"] == g.stance(2.0)[robot.leg_index("RF")]


def test_compensator_rejects_bad_shapes(robot):
    comp = fgc.OnlineCompensator(robot)
    with pytest.raises(ValueError, match=r"shape \(4, 3\)"):
        comp.update(None, np.zeros((3, 3)))
    with pytest.raises(fgc.Error, match="unknown leg 'XX'"):
        comp.update(["XX"], np.zeros((4, 3)))

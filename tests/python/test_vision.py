"""`fgc track` of a synthetic video (`fgc synth`) through the bindings."""
import csv

import numpy as np
import pytest

import fgc
from conftest import DATA


@pytest.fixture(scope="module")
def video(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("video")
    out = d / "two_tags.mkv"
    cli("synth", "--scene", DATA / "scenes" / "two_tags.yaml", "--out", out)
    return out


def test_track_equals_cli(cli, video, tmp_path):
    tracks = tmp_path / "tracks.csv"
    cli("track", video, "--out", tracks, "--tag-size-mm", "30")
    with open(tracks) as f:
        rows = list(csv.DictReader(f))
    got = fgc.track(str(video), tag_size_m=0.030)
    assert got.dtype.names[:3] == ("frame", "time_s", "tag_id")
    assert len(got) == len(rows) > 0
    for col in ("frame", "tag_id"):
        np.testing.assert_array_equal(got[col], [int(r[col]) for r in rows])
    # The CSV carries 10 significant digits (12 for time_s, 6 for margin).
    for col, tol in (("time_s", 1e-11), ("cx_px", 1e-9), ("cy_px", 1e-9), ("c0x_px", 1e-9),
                     ("c3y_px", 1e-9), ("margin", 1e-5)):
        np.testing.assert_allclose(got[col], [float(r[col]) for r in rows], rtol=tol, atol=tol,
                                   err_msg=col)
    assert not got["has_pose"].any()


def test_track_without_tags_message_equals_cli(cli, tmp_path):
    clip = DATA / "samples" / "video" / "ef1_fgc_underside.mp4"
    expected = cli.error("track", clip, "--out", tmp_path / "t.csv", "--last-frame", "5")
    with pytest.raises(fgc.Error) as e:
        fgc.track(str(clip), last_frame=5)
    assert str(e.value) == expected

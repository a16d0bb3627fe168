"""Telemetry CSV (gyro, stars, attitude) and CCSDS AEM files to and from arrays: round trips of a
3-axis run's data, the files' columns against numpy, and the hand-written AEMs of tests/data/aem/
(their attitudes derived by hand from the CCSDS quaternion convention, docs/formats.md)."""

from pathlib import Path

import numpy as np
import pytest

import pseudonoise as pn

AEM_DIR = Path(__file__).resolve().parents[2] / "tests" / "data" / "aem"


@pytest.fixture(scope="module")
def data():
    return pn.three_axis(0.37, mode="interpolate", hours=0.1, star_noise_arcsec=1.0, seed=3, data=True)["data"]


def qmul(p, q):
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def log(q):
    q = q * np.sign(q[..., :1])
    v = q[..., 1:]
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return 2 * np.arctan2(n, q[..., :1]) * v / np.where(n > 0, n, 1)


def test_gyro_csv_round_trip(tmp_path, data):
    p = tmp_path / "gyro.csv"
    pn.write_gyro_csv(p, gyro_time=data["gyro_time"], gyro_rotation=data["gyro_rotation"], gyro_index=data["gyro_index"])
    g = pn.read_gyro_csv(p)
    # Shortest round-trip decimal forms: the same float64s.
    np.testing.assert_array_equal(g["gyro_index"], data["gyro_index"])
    np.testing.assert_array_equal(g["gyro_time"], data["gyro_time"])
    np.testing.assert_array_equal(g["gyro_time_lo"], 0.0)
    np.testing.assert_array_equal(g["gyro_rotation"], data["gyro_rotation"])
    # The increment columns: φ_k = −log(R_k R_{k−1}⁻¹) (docs/formats.md), here from numpy; NaN
    # on the first row (empty in the file). The angles are ~1e-5 rad: 1e-18 rad of rounding.
    q = data["gyro_rotation"]
    expected = -log(qmul(q[1:], q[:-1] * np.array([1, -1, -1, -1])))
    assert np.all(np.isnan(g["gyro_increment"][0]))
    np.testing.assert_allclose(g["gyro_increment"][1:], expected, rtol=0, atol=1e-17)
    # Written from the increments, the rotations are rebuilt from R_0 = I: R_k · R_0⁻¹.
    p2 = tmp_path / "gyro2.csv"
    pn.write_gyro_csv(p2, gyro_time=g["gyro_time"], gyro_increment=g["gyro_increment"])
    g2 = pn.read_gyro_csv(p2)
    np.testing.assert_array_equal(g2["gyro_index"], np.arange(len(q)))
    rel = qmul(q, (q[0] * np.array([1, -1, -1, -1]))[None, :])
    np.testing.assert_allclose(g2["gyro_rotation"] * np.sign(g2["gyro_rotation"][:, :1]), rel * np.sign(rel[:, :1]), atol=1e-15)


def test_stars_csv_round_trip_and_columns(tmp_path, data):
    p = tmp_path / "stars.csv"
    keys = ("star_time", "tracker", "star", "measured", "reference")
    pn.write_stars_csv(p, trackers=2, **{k: data[k] for k in keys})
    s = pn.read_stars_csv(p, trackers=2)
    for k in keys:
        np.testing.assert_array_equal(s[k], data[k])
    # The file's focal-plane angle columns are atan2(u_x, u_z), atan2(u_y, u_z) (numpy here).
    cols = np.genfromtxt(p, delimiter=",", names=True)
    u = data["measured"]
    np.testing.assert_allclose(cols["angle_x_rad"], np.arctan2(u[:, 0], u[:, 2]), rtol=0, atol=1e-16)
    np.testing.assert_allclose(cols["angle_y_rad"], np.arctan2(u[:, 1], u[:, 2]), rtol=0, atol=1e-16)
    # A reader told of one tracker refuses tracker 1, naming the line.
    with pytest.raises(pn.PseudonoiseError, match=r"line \d+, field `tracker`: tracker 1 is unknown"):
        pn.read_stars_csv(p, trackers=1)


def test_read_files_feed_the_estimators(tmp_path, data):
    # The readers' keys are the estimators' keyword arguments (the increments aside).
    pn.write_gyro_csv(tmp_path / "g.csv", gyro_time=data["gyro_time"], gyro_rotation=data["gyro_rotation"],
                      gyro_index=data["gyro_index"])
    keys = ("star_time", "tracker", "star", "measured", "reference")
    pn.write_stars_csv(tmp_path / "s.csv", trackers=2, **{k: data[k] for k in keys})
    g = pn.read_gyro_csv(tmp_path / "g.csv")
    del g["gyro_increment"]
    s = pn.read_stars_csv(tmp_path / "s.csv", trackers=2)
    start = data["truth_attitude"][0]
    a = pn.bls(**g, **s, alignments=data["alignments"], gyro_epoch=data["gyro_epoch"], mode="interpolate", initial_attitude=start)
    direct = {k: v for k, v in data.items() if not k.startswith("truth")}
    b = pn.bls(**direct, mode="interpolate", initial_attitude=start)
    np.testing.assert_array_equal(a["attitude"], b["attitude"])
    np.testing.assert_array_equal(a["residual_arcsec"], b["residual_arcsec"])


def test_attitude_csv_round_trip(tmp_path, data):
    p = tmp_path / "attitude.csv"
    t = data["truth_time"] + 1e6  # large tags: the compensated remainder matters
    lo = np.full_like(t, 1e-11)
    pn.write_attitude_csv(p, time=t, time_lo=lo, attitude=data["truth_attitude"])
    r = pn.read_attitude_csv(p)
    np.testing.assert_array_equal(r["time"], t)
    np.testing.assert_array_equal(r["time_lo"], lo)
    np.testing.assert_array_equal(r["attitude"], data["truth_attitude"])


@pytest.mark.parametrize("version,qtype", [(1, "last"), (1, "first"), (2, "last")])
def test_aem_round_trip(tmp_path, data, version, qtype):
    p = tmp_path / "truth.aem"
    pn.write_aem(p, time=data["truth_time"], attitude=data["truth_attitude"], epoch="2026-06-01T00:00:00",
                 version=version, quaternion_type=qtype, object_id="2026-001A", comments=["a test"])
    (seg,) = pn.read_aem(p, zero="2026-06-01T00:00:00")
    assert seg["version"] == version and seg["zero"] == "2026-06-01T00:00:00.000000000"
    m = seg["metadata"]
    assert m["OBJECT_ID"] == "2026-001A" and m["TIME_SYSTEM"] == "UTC"
    assert ("ATTITUDE_DIR" in m) == (version == 1)
    assert "a test" not in seg["comments"]  # a header comment, not the segment's
    assert seg["epoch"][0] == "2026-06-01T00:00:00.000000000" and seg["epoch"][1] == "2026-06-01T00:00:02.000000000"
    # Epochs carry nanoseconds: the exposure times (multiples of 2 s) come back exactly.
    np.testing.assert_array_equal(seg["time"] + seg["time_lo"], data["truth_time"])
    # The components are written in shortest round-trip form and only negated (CCSDS A2B
    # (q1, q2, q3, qc) = (−x, −y, −z, w)): the attitudes come back exactly.
    np.testing.assert_array_equal(seg["attitude"], data["truth_attitude"])
    # Without `zero`, times count from the segment's first record.
    (seg,) = pn.read_aem(p)
    assert seg["time"][0] == 0.0 and seg["zero"] == seg["epoch"][0]


def test_aem_hand_written_files():
    c5, s5 = np.cos(np.radians(5)), np.sin(np.radians(5))
    for name in ("b1_two_segments.aem", "b2_two_segments.aem"):
        segs = pn.read_aem(AEM_DIR / name)
        assert len(segs) == 2, name
        a, b = segs
        assert a["metadata"]["OBJECT_ID"] == "1996-062A"
        # The first data line, A2B (q1, q2, q3, qc) = (0, 0, sin 5°, cos 5°): the frame
        # rotation by 10° about z, whose nalgebra quaternion is (w, x, y, z) = (cos 5°, 0, 0, −sin 5°).
        np.testing.assert_allclose(a["attitude"][0], [c5, 0, 0, -s5], rtol=0, atol=1e-16)
        # 1996-11-28T21:29:07.2555 to 22:08:03.5555 is 2336.3 s.
        assert abs(a["time"][1] - 2336.3) < 1e-9
        # The second segment holds the same attitudes (B2A and scalar first in version 1).
        np.testing.assert_allclose(b["attitude"], a["attitude"], rtol=0, atol=1e-15)
    assert pn.read_aem(AEM_DIR / "b1_two_segments.aem")[0]["version"] == 1
    assert pn.read_aem(AEM_DIR / "b2_two_segments.aem")[0]["version"] == 2
    # Through the leap second at the end of 2016: half-second steps, the leap second counted.
    (leap,) = pn.read_aem(AEM_DIR / "b1_leap_second.aem")
    np.testing.assert_array_equal(leap["time"] + leap["time_lo"], [0.0, 0.5, 1.0, 1.5, 2.0, 2.5])
    assert leap["epoch"][2] == "2016-12-31T23:59:60.000000000"


def test_file_errors(tmp_path, data):
    with pytest.raises(pn.PseudonoiseError, match="cannot open"):
        pn.read_gyro_csv(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("time,q\n")
    with pytest.raises(pn.PseudonoiseError, match="expected the header"):
        pn.read_gyro_csv(bad)
    with pytest.raises(pn.PseudonoiseError, match="header"):
        pn.read_attitude_csv(bad)
    q = data["truth_attitude"].copy()
    q[2] *= 1.01
    out = tmp_path / "x.aem"
    with pytest.raises(pn.PseudonoiseError, match="record 2, field `Q1`: must be a unit quaternion"):
        pn.write_aem(out, time=data["truth_time"], attitude=q)
    assert not out.exists()  # nothing written on failure
    with pytest.raises(pn.PseudonoiseError, match="QUATERNION_TYPE"):
        pn.write_aem(out, time=data["truth_time"], attitude=data["truth_attitude"], version=2, quaternion_type="first")
    with pytest.raises(pn.PseudonoiseError, match="version"):
        pn.write_aem(out, time=data["truth_time"], attitude=data["truth_attitude"], version=3)
    with pytest.raises(pn.PseudonoiseError, match="epoch"):
        pn.write_aem(out, time=data["truth_time"], attitude=data["truth_attitude"], epoch="yesterday")
    with pytest.raises(pn.PseudonoiseError, match="time_system"):
        pn.write_aem(out, time=data["truth_time"], attitude=data["truth_attitude"], time_system="MARS")
    t = data["truth_time"][::-1].copy()
    with pytest.raises(pn.PseudonoiseError, match="comes before"):
        pn.write_attitude_csv(tmp_path / "a.csv", time=t, attitude=data["truth_attitude"])
    with pytest.raises(pn.PseudonoiseError, match="same number of rows"):
        pn.write_attitude_csv(tmp_path / "a.csv", time=data["truth_time"][:-1], attitude=data["truth_attitude"])
    with pytest.raises(pn.PseudonoiseError, match="shape N×4"):
        pn.write_attitude_csv(tmp_path / "a.csv", time=data["truth_time"], attitude=data["truth_attitude"][:, :3])
    with pytest.raises(pn.PseudonoiseError, match="path"):
        pn.read_aem(42)

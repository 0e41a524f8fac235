"""Tests of the Python module (run by ctest with PYTHONPATH=<build>/python)."""
import json
import math
import threading

import numpy as np
import pytest

import graspscore as gs


@pytest.fixture(scope="module")
def hammer():
    return gs.load_object("hammer")


@pytest.fixture(scope="module")
def proposal(hammer):
    return gs.propose(hammer, count=20, seed=1)


def top_down(x, z, width=0.032):
    """A grasp from above on the hammer's handle (closing across it) at x along it."""
    X = np.eye(4)
    X[:3, 0] = [0, 0, -1]
    X[:3, 1] = [0, 1, 0]
    X[:3, 2] = np.cross(X[:3, 0], X[:3, 1])
    X[:3, 3] = [x, 0, z]
    return X


def test_objects_and_grippers_load_with_their_facts(hammer):
    assert hammer.name == "hammer"
    assert hammer.mass_kg == pytest.approx(0.10)
    assert hammer.X_WO.shape == (4, 4)
    assert "hammer" in gs.builtin_objects()
    fetch = gs.load_gripper()
    assert fetch.grip_force_N == pytest.approx(100.0)
    assert fetch.max_opening_m == pytest.approx(0.10)
    panda = gs.load_gripper("panda")  # the Franka hand, imported from its URDF
    assert panda.name == "panda"
    assert panda.grip_force_N == pytest.approx(70.0)
    assert panda.max_opening_m == pytest.approx(0.08)


def test_input_errors_are_value_errors_with_the_librarys_message(tmp_path):
    with pytest.raises(gs.InputError) as e:
        gs.load_object(str(tmp_path / "missing.json"))
    assert isinstance(e.value, ValueError)
    assert "missing.json" in str(e.value)
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema": "graspscore.object/1", "name": "x", "parts": [{"shape": "box", "size": [0.1, "a", 0.1]}]}')
    with pytest.raises(ValueError) as e:
        gs.load_object(str(bad))
    assert "bad.json" in str(e.value)


def test_poses_are_checked_and_errors_name_the_index(hammer):
    poses = np.stack([top_down(0.25, 0.034), top_down(0.25, 0.034)])
    poses[1, :3, :3] *= 2.0  # not orthonormal
    with pytest.raises(ValueError, match=r"poses\[1\]"):
        gs.analyze(hammer, poses)
    poses = np.stack([top_down(0.25, 0.034)])
    poses[0, 0, 3] = float("nan")
    with pytest.raises(ValueError, match="not finite"):
        gs.analyze(hammer, poses)
    with pytest.raises(ValueError, match=r"\(N, 4, 4\)"):
        gs.analyze(hammer, np.zeros((3, 4)))
    with pytest.raises(ValueError, match="widths"):
        gs.analyze(hammer, np.stack([top_down(0.25, 0.034)]), widths=[0.03, 0.03])


def test_propose_is_seeded_and_returns_arrays(hammer, proposal):
    assert proposal["poses"].shape == (20, 4, 4)
    assert proposal["poses"].dtype == np.float64
    assert len(proposal["ids"]) == 20
    again = gs.propose(hammer, count=20, seed=1)
    np.testing.assert_array_equal(proposal["poses"], again["poses"])
    other = gs.propose(hammer, count=20, seed=2)
    assert not np.array_equal(proposal["poses"], other["poses"])


def test_analyze_sees_the_hammers_head(hammer):
    # Near the CoM (by the head) the lift load is small; at the handle end it is not.
    poses = np.stack([top_down(0.255, 0.034), top_down(0.03, 0.034)])
    a = gs.analyze(hammer, poses, widths=[0.032, 0.032], ids=["com", "end"])
    assert len(a) == 2
    assert a.ids == ["com", "end"]
    assert a.lift_torques.shape == (2, 3)
    assert np.linalg.norm(a.lift_torques[1]) > 5 * np.linalg.norm(a.lift_torques[0])
    assert a.lift_stable[0] and not a.lift_stable[1]
    assert a.lift_margins[1] > 1.0 >= a.lift_margins[0]


def test_the_dict_form_is_the_analysis_file(hammer, proposal, tmp_path):
    a = gs.analyze(hammer, proposal["poses"], widths=list(proposal["widths"]), ids=proposal["ids"])
    path = tmp_path / "analysis.json"
    a.write(str(path))
    on_disk = json.loads(path.read_text())
    d = a.to_dict()
    assert d["schema"] == on_disk["schema"] == "graspscore.analysis/1"
    assert len(d["grasps"]) == 20
    for g, margin, stable in zip(d["grasps"], a.lift_margins, a.lift_stable):
        assert g["lift"]["margin"] == pytest.approx(margin)
        assert g["lift"]["stable"] == bool(stable)
    back = gs.read_analysis(str(path))
    np.testing.assert_allclose(back.lift_margins, a.lift_margins)


def strip_wall(records):
    return [{k: v for k, v in r.items() if k != "wall_ms"} for r in records]


def test_validate_streams_the_same_records_whatever_the_threads(hammer, proposal, tmp_path):
    poses, widths, ids = proposal["poses"][:4], list(proposal["widths"][:4]), proposal["ids"][:4]
    one = gs.validate(hammer, poses, widths=widths, ids=ids, tests="lift,hold", threads=1)
    out = tmp_path / "rollouts.jsonl"
    two = gs.validate(hammer, poses, widths=widths, ids=ids, tests="lift,hold", threads=2, out=str(out))
    assert len(one) == 8
    assert strip_wall(one) == strip_wall(two)
    lines = [json.loads(l) for l in out.read_text().splitlines()]
    assert lines[0]["schema"] == "graspscore.rollout/1"
    assert strip_wall(lines[1:]) == strip_wall(two)


def test_validate_lifts_the_hammer_at_its_com_and_turns_it_at_the_handle_end(hammer):
    poses = np.stack([top_down(0.255, 0.034), top_down(0.03, 0.034)])
    r = gs.validate(hammer, poses, widths=[0.032, 0.032], ids=["com", "end"], tests="lift",
                    params={"stop_when_decided": False})
    by_id = {x["grasp_id"]: x for x in r}
    assert by_id["com"]["outcome"] == "stable"
    assert by_id["end"]["outcome"] in ("rotated", "dropped")
    assert by_id["end"]["max_rotation_rad"] > math.radians(10)


def test_validate_releases_the_gil(hammer, proposal):
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    t = threading.Thread(target=tick)
    t.start()
    gs.validate(hammer, proposal["poses"][:3], widths=list(proposal["widths"][:3]), tests="lift,hold")
    stop.set()
    t.join()
    assert len(ticks) > 20  # the Python thread ran during the rollouts


def test_calibrate_and_report_from_files(hammer, proposal, tmp_path):
    poses, widths, ids = proposal["poses"], list(proposal["widths"]), proposal["ids"]
    a = gs.analyze(hammer, poses, widths=widths, ids=ids, slide_directions=8)
    a.write(str(tmp_path / "analysis.json"))
    gs.validate(hammer, poses, widths=widths, ids=ids, tests="lift,hold", threads=2,
                out=str(tmp_path / "rollouts.jsonl"))
    limits = gs.calibrate([str(tmp_path / "analysis.json")], [str(tmp_path / "rollouts.jsonl")], bootstrap=0,
                          folds=1, out=str(tmp_path / "limits.json"))
    assert limits["schema"] == "graspscore.limits/1"
    assert json.loads((tmp_path / "limits.json").read_text())["schema"] == "graspscore.limits/1"
    with pytest.raises(ValueError, match="out"):
        gs.calibrate([str(tmp_path / "analysis.json")], [str(tmp_path / "rollouts.jsonl")], bootstrap=0,
                     folds=1, out=str(tmp_path / "analysis.json"))
    s = gs.report(str(tmp_path / "analysis.json"), str(tmp_path / "report"), rollouts=str(tmp_path / "rollouts.jsonl"),
                  images=False)
    assert (tmp_path / "report" / "index.html").is_file()
    assert s["index_html"].endswith("index.html")


def test_probe_measures_a_limit_about_every_axis(hammer):
    r = gs.probe(hammer, np.stack([top_down(0.255, 0.034)]), widths=[0.032], ids=["com"])
    assert len(r["grasps"]) == 1
    assert set(r["summary"].keys()) >= {"x", "y", "z"}
    for axis in "xyz":
        assert r["summary"][axis]["n"] >= 1
        assert math.isfinite(r["summary"][axis]["median_Nm"])


BLOCK = ('{"schema": "graspscore.object/1", "name": "block", "mass_kg": 0.2, '
         '"parts": [{"name": "b", "type": "box", "size": [0.02, 0.02, 0.03], "pos": [0, 0, 0.03], "density": 1000}]}')


def test_no_output_overwrites_the_file_an_object_was_loaded_from(tmp_path):
    src = tmp_path / "can.json"
    src.write_text(BLOCK)
    obj = gs.load_object(str(src))
    poses = np.stack([top_down(0.0, 0.03)])
    (tmp_path / "link.jsonl").symlink_to(src)
    for out in (src, tmp_path / "link.jsonl", tmp_path / "." / "can.json"):
        with pytest.raises(gs.InputError, match="can.json") as e:
            gs.validate(obj, poses, widths=[0.04], tests="lift", out=str(out))
        assert str(out) in str(e.value)
    assert src.read_text() == BLOCK
    records = gs.validate(obj, poses, widths=[0.04], tests="lift", out=str(tmp_path / "r.jsonl"))
    assert len(records) == 1


def test_arguments_the_command_line_refuses_are_input_errors_naming_them(hammer):
    poses = np.stack([top_down(0.25, 0.034)])
    for k in (0, -1, 10**9):
        with pytest.raises(gs.InputError, match="slide_directions"):
            gs.analyze(hammer, poses, slide_directions=k)
        with pytest.raises(gs.InputError, match="slide_directions"):
            gs.validate(hammer, poses, slide_directions=k)
    far = poses.copy()
    far[0, 0, 3] = 1e300
    with pytest.raises(gs.InputError, match=r"poses: \[0\]\[0\]\[3\]"):
        gs.analyze(hammer, far)
    with pytest.raises(gs.InputError, match=r"widths\[0\]: beyond the gripper's opening"):
        gs.analyze(hammer, poses, widths=[5.0])
    with pytest.raises(gs.InputError, match=r"ids\[1\]: duplicate id"):
        gs.analyze(hammer, np.concatenate([poses, poses]), ids=["a", "a"])
    with pytest.raises(gs.InputError, match="params"):
        gs.validate(hammer, poses, params={"lift_height_m": float("nan")})
    for seed in (-1, 2**63, 1.5, "1"):
        with pytest.raises(gs.InputError, match="seed"):
            gs.propose(hammer, count=2, seed=seed)
    with pytest.raises(gs.InputError, match="count"):
        gs.propose(hammer, count=0)
    # What the stub says it takes (ArrayLike), it takes: nested lists are poses too.
    assert len(gs.analyze(hammer, poses.tolist())) == 1
    assert len(gs.analyze(hammer, [top_down(0.25, 0.034)])) == 1

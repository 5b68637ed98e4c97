"""Scores: ATE, RPE, map precision/recall/F1, Kuemmerle relations, CLI."""

import json
import os
import subprocess

import numpy as np
import pytest

from minor.evaluate import main
from minor.map_io import MapData, write_map
from minor.map_metrics import dilate, map_quality, resample_to_grid
from minor.relations import Relations, load_relations, relations_error
from minor.scores import evaluate
from minor.trajectory import (Trajectory, interpolate, save_csv, se2_compose,
                              se2_inverse, se2_relative, wrap_angle)
from minor.trajectory_metrics import (align_se2, ate_aligned, ate_unaligned,
                                      map_to_world_from_truth, rpe_per_metre)

HERE = os.path.dirname(os.path.realpath(__file__))  # through the workspace link too
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
DATA = os.path.join(REPO, "..", "shared", "data")


def _curvy(n=200, dt=0.1):
    """A smooth, non-degenerate true trajectory (world frame)."""
    t = np.arange(n) * dt
    x = 2.0 * np.cos(0.05 * t * 2 * np.pi) + 0.1 * t
    y = 1.5 * np.sin(0.05 * t * 2 * np.pi)
    th = np.arctan2(np.gradient(y), np.gradient(x))
    return Trajectory(t, np.column_stack([x, y, th]))


# --- ATE --------------------------------------------------------------------

def test_align_recovers_rigid_transform():
    rng = np.random.default_rng(0)
    src = rng.uniform(-5, 5, (30, 2))
    T = np.array([1.5, -2.0, 0.7])
    dst = se2_compose(T[None], np.column_stack([src, np.zeros(30)]))[:, :2]
    np.testing.assert_allclose(align_se2(src, dst), T, atol=1e-10)


def test_ate_zero_for_identical():
    gt = _curvy()
    for res in (ate_aligned(gt.poses, gt.poses),
                ate_unaligned(gt.poses, gt.poses, (0, 0, 0)),
                ate_unaligned(gt.poses, gt.poses)):
        assert res["rmse_m"] == pytest.approx(0, abs=1e-12)
        assert res["max_m"] == pytest.approx(0, abs=1e-12)
        assert res["heading_rmse_deg"] == pytest.approx(0, abs=1e-9)
        assert res["n"] == len(gt)


def test_ate_known_offset():
    gt = _curvy()
    est = gt.poses + [0.3, 0.4, 0.0]
    un = ate_unaligned(est, gt.poses, map_to_world=(0, 0, 0))
    assert un["rmse_m"] == pytest.approx(0.5)
    assert un["max_m"] == pytest.approx(0.5)
    assert un["anchor"] == "map_to_world"
    al = ate_aligned(est, gt.poses)
    assert al["rmse_m"] == pytest.approx(0, abs=1e-9)
    np.testing.assert_allclose(al["alignment"], [-0.3, -0.4, 0], atol=1e-9)


def test_alignment_removes_rigid_transform_unaligned_sees_it():
    gt = _curvy()
    T = np.array([0.8, -0.5, 0.4])  # map frame pose in world
    est = se2_compose(se2_inverse(T)[None], gt.poses)  # estimate in map frame
    assert ate_aligned(est, gt.poses)["rmse_m"] == pytest.approx(0, abs=1e-9)
    assert ate_unaligned(est, gt.poses, T)["rmse_m"] == pytest.approx(0, abs=1e-9)
    # Ignoring the transform: the error is the distance T moves each point.
    wrong = ate_unaligned(est, gt.poses, (0, 0, 0))
    expect = np.hypot(*(gt.poses[:, :2] - est[:, :2]).T)
    assert wrong["max_m"] == pytest.approx(expect.max())
    assert wrong["rmse_m"] == pytest.approx(np.sqrt(np.mean(expect ** 2)))
    assert wrong["heading_rmse_deg"] == pytest.approx(np.degrees(0.4))


def test_unaligned_first_pose_anchor_is_start_pose():
    gt = _curvy()
    start = gt.poses[0]
    est = se2_relative(start[None], gt.poses)  # map frame starts at the robot
    np.testing.assert_allclose(est[0], 0, atol=1e-12)
    res = ate_unaligned(est, gt.poses)
    assert res["anchor"] == "first_pose"
    assert res["rmse_m"] == pytest.approx(0, abs=1e-9)
    np.testing.assert_allclose(res["alignment"], start, atol=1e-12)


def test_alignment_never_worse_than_unaligned_with_noise():
    gt = _curvy()
    rng = np.random.default_rng(4)
    est = gt.poses + np.column_stack([rng.normal(0, 0.05, (len(gt), 2)),
                                      np.zeros(len(gt))]) + [0.2, 0, 0]
    al = ate_aligned(est, gt.poses)["rmse_m"]
    un = ate_unaligned(est, gt.poses, (0, 0, 0))["rmse_m"]
    assert 0.03 < al < un


# --- RPE --------------------------------------------------------------------

def _line(n=101, step=0.1):
    x = np.arange(n) * step
    return np.column_stack([x, np.zeros(n), np.zeros(n)])


def test_rpe_zero_for_identical_and_scale_drift():
    gt = _line()
    res = rpe_per_metre(gt, gt)
    assert res["n_segments"] == 91
    assert res["trans_mean_m_per_m"] == pytest.approx(0, abs=1e-12)
    est = gt * [1.05, 1, 1]  # odometry 5 % long
    res = rpe_per_metre(est, gt, 1.0)
    assert res["trans_mean_m_per_m"] == pytest.approx(0.05, rel=1e-6)
    assert res["trans_max_m_per_m"] == pytest.approx(0.05, rel=1e-6)
    assert res["rot_mean_deg_per_m"] == pytest.approx(0, abs=1e-9)
    res2 = rpe_per_metre(est, gt, 2.0)
    assert res2["trans_mean_m_per_m"] == pytest.approx(0.05, rel=1e-6)
    assert res2["n_segments"] == 81


def test_rpe_heading_drift():
    gt = _line()
    k = 0.02  # rad per metre: the estimate curves while the truth is straight
    s = gt[:, 0]
    est = np.column_stack([np.sin(k * s) / k, (1 - np.cos(k * s)) / k, k * s])
    res = rpe_per_metre(est, gt, 1.0)
    assert res["rot_mean_deg_per_m"] == pytest.approx(np.degrees(k), rel=1e-6)
    chord_err = np.hypot(np.sin(k) / k - 1, (1 - np.cos(k)) / k)
    assert res["trans_mean_m_per_m"] == pytest.approx(chord_err, rel=1e-6)


def test_rpe_too_short():
    assert rpe_per_metre(_line(5), _line(5), 1.0)["n_segments"] == 0


# --- maps -------------------------------------------------------------------

def _room(rows=40, cols=60, res=0.1, origin=(-1.0, -2.0, 0.0)):
    occ = np.full((rows, cols), -1, dtype=np.int8)
    occ[5:35, 5:55] = 0
    occ[5, 5:55] = occ[34, 5:55] = 100
    occ[5:35, 5] = occ[5:35, 54] = 100
    occ[15:25, 30] = 100  # a pillar wall inside
    return MapData(occ, res, origin)


def test_dilate_8_neighbourhood():
    m = np.zeros((5, 5), bool)
    m[2, 2] = True
    assert dilate(m, 1).sum() == 9
    assert dilate(m, 2).sum() == 25
    assert dilate(m, 0).sum() == 1


def test_map_identical_is_perfect():
    gt = _room()
    q = map_quality(gt, gt)
    assert q["precision"] == q["recall"] == q["f1"] == 1.0
    assert q["free_agreement"] == 1.0 and q["free_coverage"] == 1.0
    assert q["n_pred_occupied"] == q["n_gt_occupied"] == int((gt.occupancy == 100).sum())


def test_map_one_cell_tolerated_two_cells_not():
    gt = _room()
    res = gt.resolution
    for shift, perfect in ((1, True), (2, False)):
        est = MapData(gt.occupancy, res, (gt.origin[0] + shift * res,
                                          gt.origin[1], 0.0))
        q = map_quality(est, gt)
        if perfect:
            assert q["f1"] == pytest.approx(1.0)
        else:
            # Vertical walls (31 + 31 + 10 cells) move out of tolerance.
            assert q["precision"] < 0.8 and q["recall"] < 0.8
            assert q["f1"] < 0.8
    # Shifted by one cell but judged with zero tolerance: far from perfect.
    est = MapData(gt.occupancy, res, (gt.origin[0] + res, gt.origin[1], 0.0))
    assert map_quality(est, gt, tolerance_cells=0)["f1"] < 0.8


def test_map_different_origin_and_size():
    gt = _room()
    big = np.full((70, 100), -1, dtype=np.int8)
    big[12:52, 23:83] = gt.occupancy  # same world content, other grid
    est = MapData(big, gt.resolution, (gt.origin[0] - 23 * gt.resolution,
                                       gt.origin[1] - 12 * gt.resolution, 0.0))
    q = map_quality(est, gt)
    assert q["f1"] == pytest.approx(1.0)
    assert q["free_agreement"] == 1.0 and q["free_coverage"] == 1.0


def test_map_finer_estimate_resolution():
    gt = _room()
    fine = np.repeat(np.repeat(gt.occupancy, 2, axis=0), 2, axis=1)
    # Keep only one of the two sub-cells of every wall: a thin wall.
    thin = fine.copy()
    thin[(fine == 100) & ((np.indices(fine.shape).sum(axis=0) % 2) == 1)] = 0
    est = MapData(thin, gt.resolution / 2, gt.origin)
    q = map_quality(est, gt)
    assert q["f1"] == pytest.approx(1.0)
    assert q["est_resolution_m"] == pytest.approx(0.05)


def test_map_coarser_estimate_resolution():
    gt = _room(rows=40, cols=60)
    coarse = gt.occupancy.reshape(20, 2, 30, 2)
    occ = np.where((coarse == 100).any(axis=(1, 3)), 100,
                   np.where((coarse == 0).all(axis=(1, 3)), 0, -1)).astype(np.int8)
    est = MapData(occ, gt.resolution * 2, gt.origin)
    q = map_quality(est, gt)
    assert q["recall"] == pytest.approx(1.0)
    assert q["precision"] > 0.9


def test_map_to_world_with_rotation():
    gt = _room()
    rows, cols = gt.occupancy.shape
    r = gt.resolution
    # The same grid turned by 90 deg: est[i, j] = gt[j, cols - 1 - i].
    rotated = gt.occupancy.T[::-1].copy()
    world_origin = np.array([gt.origin[0] + cols * r, gt.origin[1], np.pi / 2])
    start = np.array([0.7, -0.3, np.pi / 2])  # map frame in the world
    origin_in_map = se2_relative(start, world_origin)
    assert abs(wrap_angle(origin_in_map[2])) < 1e-12
    est = MapData(rotated, r, tuple(origin_in_map))
    q = map_quality(est, gt, map_to_world=start)
    assert q["f1"] == pytest.approx(1.0)
    assert q["free_agreement"] == pytest.approx(1.0)
    assert q["free_coverage"] == pytest.approx(1.0)
    assert map_quality(est, gt)["f1"] < 0.5  # frames ignored: wrong


def test_map_free_space_and_coverage():
    gt = _room()
    occ = gt.occupancy.copy()
    occ[:, 30:] = -1  # estimate saw only the left part
    occ[10:12, 10:12] = 100  # a false obstacle in free space
    est = MapData(occ, gt.resolution, gt.origin)
    q = map_quality(est, gt)
    free = gt.occupancy == 0
    observed = free & (occ >= 0)
    assert q["free_coverage"] == pytest.approx(observed.sum() / free.sum())
    assert q["free_agreement"] == pytest.approx((observed.sum() - 4) / observed.sum())
    assert q["precision"] < 1.0 and q["recall"] < 1.0


def test_map_occupied_outside_gt_counts_as_false_positive():
    gt = _room()
    big = np.full((40, 80), -1, dtype=np.int8)
    big[:, :60] = gt.occupancy
    big[20, 70] = 100  # beyond the GT grid
    est = MapData(big, gt.resolution, gt.origin)
    grid, n_out = resample_to_grid(est, gt)
    assert n_out == 1
    np.testing.assert_array_equal(grid, gt.occupancy)
    q = map_quality(est, gt)
    assert q["n_pred_outside_gt"] == 1
    assert q["precision"] == pytest.approx(q["n_gt_occupied"] / (q["n_gt_occupied"] + 1))


# --- Kuemmerle relations ------------------------------------------------------

def _relations_for(gt, pairs):
    i, j = np.asarray(pairs).T
    return Relations(gt.t[i], gt.t[j], se2_relative(gt.poses[i], gt.poses[j]))


def test_relations_perfect_estimate_is_zero():
    gt = _curvy()
    pairs = [(k, k + 3) for k in range(0, 190, 3)] + [(0, 150), (20, 180)]
    rel = _relations_for(gt, pairs)
    # Any rigid motion of the whole estimate must not matter.
    est = gt.transformed([3.0, -1.0, 1.0])
    res = relations_error(est, rel)
    assert res["n_used"] == len(pairs) and res["n_unmatched"] == 0
    for key in ("trans_mean_m", "trans_std_m", "trans_sq_mean_m2",
                "rot_mean_deg", "rot_sq_mean_deg2"):
        assert res[key] == pytest.approx(0, abs=1e-9)


def test_relations_constant_error_per_relation():
    gt = _curvy()
    pairs = [(k, k + 1) for k in range(len(gt) - 1)]
    rel = _relations_for(gt, pairs)
    E = np.array([0.06, -0.08, 0.02])  # 0.1 m and 0.02 rad per relation
    poses = [np.zeros(3)]
    for p in rel.poses:
        poses.append(se2_compose(se2_compose(poses[-1], p), E))
    est = Trajectory(gt.t, np.array(poses))
    res = relations_error(est, rel)
    assert res["n_used"] == len(pairs)
    assert res["trans_mean_m"] == pytest.approx(0.1)
    assert res["trans_std_m"] == pytest.approx(0, abs=1e-9)
    assert res["trans_sq_mean_m2"] == pytest.approx(0.01)
    assert res["rot_mean_deg"] == pytest.approx(np.degrees(0.02))
    assert res["rot_sq_mean_deg2"] == pytest.approx(np.degrees(0.02) ** 2)
    assert res["rot_std_deg"] == pytest.approx(0, abs=1e-9)


def test_relations_mixed_errors_mean_std_and_wrap():
    t = np.array([0.0, 1.0, 2.0])
    est = Trajectory(t, [[0, 0, 0], [1, 0, 0], [2, 0, 0]])
    # True relations: exact, 0.3 m off, and 350 deg turned (= -10 deg error).
    rel = Relations(np.array([0.0, 1.0, 0.0]), np.array([1.0, 2.0, 2.0]),
                    np.array([[1, 0, 0], [1.3, 0, 0], [2, 0, np.radians(350)]]))
    res = relations_error(est, rel)
    trans = np.array([0.0, 0.3, 0.0])
    rot = np.array([0.0, 0.0, 10.0])
    assert res["trans_mean_m"] == pytest.approx(trans.mean())
    assert res["trans_std_m"] == pytest.approx(trans.std())
    assert res["trans_sq_std_m2"] == pytest.approx((trans ** 2).std())
    assert res["rot_mean_deg"] == pytest.approx(rot.mean())
    assert res["rot_std_deg"] == pytest.approx(rot.std())
    assert res["rot_max_deg"] == pytest.approx(10.0)


def test_relations_stamp_matching_tolerance():
    gt = _curvy(20)
    rel = _relations_for(gt, [(0, 1), (1, 2), (2, 3)])
    rel.t2 = rel.t2 + np.array([0.0005, 0.0, 0.05])  # last one has no pose
    res = relations_error(gt, rel)
    assert (res["n_used"], res["n_unmatched"]) == (2, 1)
    res = relations_error(gt, rel, max_dt=1e-4)
    assert (res["n_used"], res["n_unmatched"]) == (1, 2)
    empty = relations_error(Trajectory([], np.zeros((0, 3))), rel)
    assert empty["n_used"] == 0 and "trans_mean_m" not in empty


def test_load_relations_format(tmp_path):
    path = tmp_path / "x.relations"
    path.write_text("1.0 2.0 0.5 0.1 0 0 0 0.2\n\n3.0 4.0 -0.5 0 0 0 0 -0.1\n")
    rel = load_relations(str(path))
    assert len(rel) == 2
    np.testing.assert_allclose(rel.poses[0], [0.5, 0.1, 0.2])
    np.testing.assert_allclose(rel.t2, [2.0, 4.0])
    path.write_text("1.0 2.0 0.5\n")
    with pytest.raises(ValueError):
        load_relations(str(path))


@pytest.mark.parametrize("name,count", [("aces", 1279), ("fr079", 1685)])
def test_real_relations_files(name, count):
    path = os.path.join(DATA, name + ".relations")
    if not os.path.isfile(path):
        pytest.skip("%s not found (shared data directory %s absent)" % (path, DATA))
    with open(path) as f:
        lines = [ln.split() for ln in f if ln.strip()]
    assert len(lines) == count
    assert all(len(ln) == 8 for ln in lines)
    rel = load_relations(path)
    assert len(rel) == count
    first = [float(v) for v in lines[0]]
    np.testing.assert_allclose([rel.t1[0], rel.t2[0]], first[:2])
    np.testing.assert_allclose(rel.poses[0], [first[2], first[3], first[7]])
    assert np.all(rel.t2 > rel.t1)
    assert np.all(np.abs(rel.poses[:, 2]) <= np.pi + 1e-6)
    # An estimate standing still at every relation stamp: every relation
    # matches and the error is the true relative motion itself.
    stamps = np.unique(np.concatenate([rel.t1, rel.t2]))
    still = Trajectory(stamps, np.zeros((len(stamps), 3)))
    res = relations_error(still, rel)
    assert res["n_used"] == count and res["n_unmatched"] == 0
    assert res["trans_mean_m"] == pytest.approx(
        np.mean(np.hypot(rel.poses[:, 0], rel.poses[:, 1])))


# --- top level and CLI --------------------------------------------------------

def _run_files(tmp_path):
    gt = _curvy()
    start = gt.poses[0]
    est = Trajectory(gt.t, se2_relative(start[None], gt.poses))
    est.poses[:, 0] += 0.01 * np.arange(len(est))  # growing error along x
    save_csv(str(tmp_path / "gt.csv"), gt)
    save_csv(str(tmp_path / "est.csv"), est)
    room = _room()
    write_map(str(tmp_path / "gt_map"), room.occupancy, room.resolution, room.origin)
    # The same map saved by SLAM in the map frame (origin turned by the start).
    write_map(str(tmp_path / "est_map"), room.occupancy, room.resolution,
              se2_relative(start, np.asarray(room.origin)))
    rel = _relations_for(gt, [(k, k + 5) for k in range(0, 190, 5)])
    with open(tmp_path / "run.relations", "w") as f:
        for a, b, p in zip(rel.t1, rel.t2, rel.poses):
            f.write("%.6f %.6f %.6f %.6f 0 0 0 %.6f\n" % (a, b, p[0], p[1], p[2]))
    return gt, est, start


def test_evaluate_combines_sections(tmp_path):
    gt, est, start = _run_files(tmp_path)
    scores = evaluate(est, gt, map_to_world=start)
    assert set(scores) >= {"ate", "ate_unaligned", "rpe", "association"}
    assert "map" not in scores and "relations" not in scores
    assert scores["ate_unaligned"]["max_m"] == pytest.approx(0.01 * (len(est) - 1),
                                                             rel=1e-6)
    assert scores["ate"]["rmse_m"] <= scores["ate_unaligned"]["rmse_m"]


def test_main_writes_json(tmp_path, capsys):
    gt, est, start = _run_files(tmp_path)
    out = tmp_path / "out" / "scores.json"
    rc = main(["--traj", str(tmp_path / "est.csv"), "--gt", str(tmp_path / "gt.csv"),
               "--map", str(tmp_path / "est_map.yaml"),
               "--gt-map", str(tmp_path / "gt_map.yaml"),
               "--relations", str(tmp_path / "run.relations"),
               "--map-to-world", *map(str, start), "--json", str(out)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "ATE, SE(2)-aligned" in text and "Kuemmerle relations" in text
    scores = json.loads(out.read_text())
    assert scores["map"]["f1"] == pytest.approx(1.0)
    assert scores["relations"]["n_used"] == 38
    assert scores["ate_unaligned"]["max_m"] == pytest.approx(0.01 * (len(est) - 1),
                                                             abs=1e-4)
    assert main(["--traj", str(tmp_path / "est.csv"),
                 "--map", str(tmp_path / "gt_map.yaml")]) == 2


def test_map_to_world_from_truth_is_the_truth_at_the_first_stamp():
    gt = _curvy()
    first = 40  # SLAM's first scan 4 s after the ground truth began
    est = Trajectory(gt.t[first:], se2_relative(gt.poses[first][None], gt.poses[first:]))
    pose, t = map_to_world_from_truth(est, gt)
    assert t == est.t[0]
    np.testing.assert_allclose(pose, gt.poses[first], atol=1e-12)
    assert np.hypot(*(pose[:2] - gt.poses[0][:2])) > 1.0  # not the start pose
    # Between ground-truth samples: the interpolated truth.
    between = Trajectory(est.t + 0.05, est.poses)
    pose, t = map_to_world_from_truth(between, gt)
    np.testing.assert_allclose(pose, interpolate(gt, [t])[0][0], atol=1e-12)
    # Ground truth starting after the first scan: its first stamp, the estimate
    # there composed out, gives the same frame.
    pose, t = map_to_world_from_truth(est, Trajectory(gt.t[first + 10:], gt.poses[first + 10:]))
    assert t == gt.t[first + 10]
    np.testing.assert_allclose(pose, gt.poses[first], atol=1e-9)
    assert map_to_world_from_truth(est, Trajectory([], np.zeros((0, 3)))) is None


def _late_first_scan_files(tmp_path):
    """A run whose first processed scan came 4 s after the ground truth began,
    the robot 1.7 m and 85 degrees from the world's start pose by then; the map
    and trajectory are in the frame of the base at that scan."""
    gt = _curvy()
    first = 40
    frame = gt.poses[first]
    est = Trajectory(gt.t[first:], se2_relative(frame[None], gt.poses[first:]))
    save_csv(str(tmp_path / "gt.csv"), gt)
    save_csv(str(tmp_path / "est.csv"), est)
    room = _room()
    write_map(str(tmp_path / "gt_map"), room.occupancy, room.resolution, room.origin)
    write_map(str(tmp_path / "est_map"), room.occupancy, room.resolution,
              se2_relative(frame, np.asarray(room.origin)))
    args = ["--traj", str(tmp_path / "est.csv"), "--gt", str(tmp_path / "gt.csv"),
            "--map", str(tmp_path / "est_map.yaml"), "--gt-map", str(tmp_path / "gt_map.yaml")]
    return gt, est, frame, args


def test_main_derives_map_to_world_from_the_first_stamp(tmp_path, capsys):
    gt, est, frame, args = _late_first_scan_files(tmp_path)
    out = tmp_path / "scores.json"
    assert main(args + ["--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "map to world: x %.3f m, y %.3f m, yaw %.3f rad (the ground truth at t = %.3f s, " \
        "the trajectory's first stamp)" % (tuple(frame) + (est.t[0],)) in text
    scores = json.loads(out.read_text())
    np.testing.assert_allclose(scores["map_to_world"]["pose"], frame, atol=1e-6)
    assert scores["map"]["f1"] == pytest.approx(1.0)
    assert scores["ate_unaligned"]["rmse_m"] == pytest.approx(0, abs=1e-5)
    # The world's start pose, where the ground truth begins, is not the map frame:
    # scored through it the same map is far off (0.38 instead of 0.93 on a demo run).
    start = gt.poses[0]
    assert main(args + ["--map-to-world", *map(str, start), "--json", str(out)]) == 0
    scores = json.loads(out.read_text())
    assert scores["map_to_world"]["source"] == "--map-to-world"
    assert scores["map"]["f1"] < 0.5
    assert scores["ate_unaligned"]["rmse_m"] > 1.0


def test_help_says_which_pose_the_map_frame_is(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "the robot's base pose at the FIRST PROCESSED scan" in text
    assert "not the world's start pose" in text


def test_main_scores_a_map_without_trajectory(tmp_path, capsys):
    room = _room()
    frame = np.array([0.7, -0.3, 0.4])  # the map frame's pose in the world
    occ = room.occupancy.copy()
    occ[10:12, 10:12] = 100  # four false cells, far from any wall
    write_map(str(tmp_path / "gt_map"), room.occupancy, room.resolution, room.origin)
    write_map(str(tmp_path / "est_map"), occ, room.resolution,
              se2_relative(frame, np.asarray(room.origin)))
    maps = ["--map", str(tmp_path / "est_map.yaml"), "--gt-map", str(tmp_path / "gt_map.yaml")]
    out = tmp_path / "scores.json"
    assert main(maps + ["--map-to-world", *map(str, frame), "--json", str(out)]) == 0
    assert "Map vs ground truth" in capsys.readouterr().out
    scores = json.loads(out.read_text())
    assert set(scores) == {"map", "map_to_world"}  # no trajectory sections
    walls = int((room.occupancy == 100).sum())
    free = int((room.occupancy == 0).sum())
    assert scores["map"]["recall"] == 1.0
    assert scores["map"]["precision"] == pytest.approx(walls / (walls + 4))
    assert scores["map"]["free_agreement"] == pytest.approx((free - 4) / free)
    assert scores["map"]["free_coverage"] == pytest.approx(1.0)
    # Without the frame the map is taken to be in the world frame: wrong here.
    assert main(maps + ["--json", str(out)]) == 0
    assert json.loads(out.read_text())["map"]["f1"] < 0.5


def test_main_rejects_what_it_cannot_score(tmp_path, capsys):
    gt, est, start = _run_files(tmp_path)
    assert main([]) == 2
    assert main(["--gt", str(tmp_path / "gt.csv")]) == 2
    assert main(["--relations", str(tmp_path / "run.relations"),
                 "--map", str(tmp_path / "est_map.yaml"),
                 "--gt-map", str(tmp_path / "gt_map.yaml")]) == 2
    assert "give --traj" in capsys.readouterr().err
    with pytest.raises(ValueError):
        evaluate(None, gt)


def test_script_runs_from_source_tree(tmp_path):
    gt, est, start = _run_files(tmp_path)
    script = os.path.join(REPO, "minor", "scripts", "evaluate")
    assert os.access(script, os.X_OK)
    env = dict(os.environ)
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    env.pop("PYTHONPATH", None)
    proc = subprocess.run([script, "--traj", str(tmp_path / "est.csv"),
                           "--gt", str(tmp_path / "gt.csv"),
                           "--json", str(tmp_path / "s.json")],
                          env=env, cwd=str(tmp_path), capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "RMSE" in proc.stdout
    assert json.loads((tmp_path / "s.json").read_text())["ate"]["n"] == len(est)


def test_map_recall_counts_only_walls_the_run_saw():
    gt = _room()
    est_occ = gt.occupancy.copy()
    # The run never explored the right third: unknown there, right wall included.
    est_occ[:, 40:] = -1
    q = map_quality(MapData(est_occ, gt.resolution, gt.origin), gt)
    assert q["precision"] == 1.0
    assert q["recall"] == 1.0  # every wall it saw is in the map
    assert q["recall_all"] < 0.8 and q["wall_coverage"] < 0.8
    # A seen wall that the map misses still counts against it.
    est_occ[34, 5:39] = 0
    q = map_quality(MapData(est_occ, gt.resolution, gt.origin), gt)
    assert q["recall"] < 0.8

"""Run report and map rendering produce real files with real images."""

import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from minor.map_io import MapData, write_map  # noqa: E402
from minor.report import render_map_png, write_report  # noqa: E402
from minor.scores import evaluate, score_rows  # noqa: E402
from minor.trajectory import Trajectory, se2_relative  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _png_ok(path):
    assert os.path.isfile(path), path
    assert os.path.getsize(path) > 1000
    with open(path, "rb") as f:
        assert f.read(8) == PNG_MAGIC
    img = mpimg.imread(path)
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
    # Not a blank canvas: a map or a path was drawn.
    assert np.ptp(img[..., :3]) > 0.5
    return img


def _world():
    occ = np.full((60, 80), -1, dtype=np.int8)
    occ[5:55, 5:75] = 0
    occ[5, 5:75] = occ[54, 5:75] = 100
    occ[5:55, 5] = occ[5:55, 74] = 100
    gt_map = MapData(occ, 0.1, (-4.0, -3.0, 0.0))
    t = np.arange(0, 60, 0.2)
    gt = Trajectory(t, np.column_stack([2.0 * np.cos(0.1 * t), 1.5 * np.sin(0.1 * t),
                                        0.1 * t + np.pi / 2]))
    start = gt.poses[0]
    est = Trajectory(t, se2_relative(start[None], gt.poses))
    est.poses[:, :2] += 0.002 * np.arange(len(t))[:, None]
    est_map = MapData(occ, 0.1, tuple(se2_relative(start, np.array(gt_map.origin))))
    return gt, est, gt_map, est_map, start


def test_render_map_png_variants(tmp_path):
    gt, est, gt_map, est_map, start = _world()
    a = _png_ok(render_map_png(gt_map, str(tmp_path / "a.png")))
    b = _png_ok(render_map_png(gt_map, str(tmp_path / "sub" / "b.png"),
                               trajectories=[("truth", gt, "tab:green"), est.poses],
                               title="with paths"))
    assert a.shape == b.shape and not np.array_equal(a, b)
    # From a YAML file, in the map frame turned into the world.
    yaml_path = write_map(str(tmp_path / "est"), est_map.occupancy,
                          est_map.resolution, est_map.origin)
    _png_ok(render_map_png(yaml_path, str(tmp_path / "c.png"),
                           trajectories=[gt], map_to_world=start))
    # No map at all: just the path.
    _png_ok(render_map_png(None, str(tmp_path / "d.png"), trajectories=[gt.xy]))


def test_write_report_full(tmp_path):
    gt, est, gt_map, est_map, start = _world()
    scores = evaluate(est, gt, est_map, gt_map, map_to_world=start)
    assert scores["map"]["f1"] == pytest.approx(1.0)
    out = tmp_path / "report"
    path = write_report(str(out), est, gt, est_map, gt_map, scores, start,
                        "Test run")
    assert path == str(out / "report.md")
    md = (out / "report.md").read_text()
    assert md.startswith("# Test run")
    for name in ("map_estimate.png", "map_gt.png", "errors.png"):
        _png_ok(str(out / name))
        assert "(%s)" % name in md
    # Every score row of the table is in the markdown.
    rows = score_rows(scores)
    assert rows
    for sec, label, text, unit in rows:
        assert "| %s | %s |" % (label, text) in md
    assert "%.4f" % scores["ate"]["rmse_m"] in md


def test_write_report_without_ground_truth(tmp_path):
    gt, est, gt_map, est_map, start = _world()
    scores = evaluate(est)
    path = write_report(str(tmp_path), est, None, est_map, None, scores, start)
    assert os.path.isfile(path)
    _png_ok(str(tmp_path / "map_estimate.png"))
    assert not (tmp_path / "errors.png").exists()
    assert not (tmp_path / "map_gt.png").exists()
    assert "errors.png" not in open(path).read()


def test_main_report_option(tmp_path, capsys):
    from minor.evaluate import main
    from minor.trajectory import save_csv
    gt, est, gt_map, est_map, start = _world()
    save_csv(str(tmp_path / "gt.csv"), gt)
    save_csv(str(tmp_path / "est.csv"), est)
    rc = main(["--traj", str(tmp_path / "est.csv"), "--gt", str(tmp_path / "gt.csv"),
               "--report", str(tmp_path / "rep"), "--title", "CLI run"])
    assert rc == 0
    assert "report:" in capsys.readouterr().out
    assert (tmp_path / "rep" / "report.md").read_text().startswith("# CLI run")
    _png_ok(str(tmp_path / "rep" / "errors.png"))

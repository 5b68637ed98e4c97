"""minor.binaries: where the tools and tests find slam_offline."""

import os

from minor import binaries


def _exe(path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write("#!/bin/sh\n")
    os.chmod(path, 0o755)
    return path


def test_env_wins_even_when_wrong(monkeypatch):
    monkeypatch.setenv("MINOR_SLAM_OFFLINE", "/no/such/slam_offline")
    assert binaries.find_slam_offline() == "/no/such/slam_offline"


def test_checkout_build_then_path(tmp_path, monkeypatch):
    monkeypatch.delenv("MINOR_SLAM_OFFLINE", raising=False)
    repo = tmp_path / "repo"
    (repo / "minor").mkdir(parents=True)
    (repo / "minor" / "package.xml").write_text("<package/>")
    monkeypatch.setattr(binaries, "_REPO", str(repo))
    bin_dir = tmp_path / "bin"
    on_path = _exe(str(bin_dir / "slam_offline"))
    monkeypatch.setenv("PATH", str(bin_dir))   # and no catkin_find on it
    assert binaries.checkout_workspace() == str(repo / "build" / "ws")
    assert binaries.find_slam_offline() == on_path   # not built in the checkout
    built = _exe(str(repo / "build" / "ws" / "devel" / "lib" / "minor" / "slam_offline"))
    assert binaries.find_slam_offline() == built


def test_installed_package_has_no_checkout(tmp_path, monkeypatch):
    monkeypatch.delenv("MINOR_SLAM_OFFLINE", raising=False)
    monkeypatch.setattr(binaries, "_REPO", str(tmp_path))   # no minor/package.xml
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    assert binaries.checkout_workspace() is None
    assert binaries.find_slam_offline() is None


def test_catkin_find_answers_for_sourced_workspaces(tmp_path, monkeypatch):
    monkeypatch.delenv("MINOR_SLAM_OFFLINE", raising=False)
    monkeypatch.setattr(binaries, "_REPO", str(tmp_path))
    ws_bin = _exe(str(tmp_path / "ws" / "lib" / "minor" / "slam_offline"))
    bin_dir = tmp_path / "bin"
    catkin_find = _exe(str(bin_dir / "catkin_find"))
    with open(catkin_find, "w") as f:   # a stand-in printing one match per line
        f.write("#!/bin/sh\necho /not/executable\necho '%s'\n" % ws_bin)
    monkeypatch.setenv("PATH", "%s:/usr/bin:/bin" % bin_dir)
    assert binaries.find_slam_offline() == ws_bin

"""Commands that write several files check every output before writing any of them."""

import pytest

from kinedyn.cli import main


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("command", [["traj"], ["torques"], ["simulate", "--q0", "0", "-1", "1", "--duration", "0.2"]])
def test_same_file_twice_is_refused_before_writing(capsys, tmp_path, command):
    same = tmp_path / "out.json"
    code, out, err = run(capsys, *command, "--csv", same, "--json", same)
    assert code == 2 and err.count("\n") == 1 and "both name" in err
    assert list(tmp_path.iterdir()) == []


def test_a_bad_last_output_leaves_no_first_output(capsys, tmp_path):
    code, _, err = run(capsys, "traj", "--csv", tmp_path / "a.csv", "--json", tmp_path / "b.json",
                       "--npz", tmp_path / "missing" / "c.npz")
    assert code == 2 and "does not exist" in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "sub").mkdir()
    code, _, err = run(capsys, "torques", "--csv", tmp_path / "sub", "--json", tmp_path / "t.json")
    assert code == 2 and "is a folder" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sub"]


def test_written_files_get_ordinary_permissions(capsys, tmp_path):
    import os

    umask = os.umask(0o022)
    try:
        assert run(capsys, "init", tmp_path / "arm.toml")[0] == 0
        assert run(capsys, "traj", "--csv", tmp_path / "m.csv")[0] == 0
        assert run(capsys, "urdf", tmp_path / "arm.toml", "-o", tmp_path / "arm.urdf")[0] == 0
        assert run(capsys, "init-study", tmp_path / "s.toml")[0] == 0
    finally:
        os.umask(umask)
    for name in ("arm.toml", "m.csv", "arm.urdf", "s.toml"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o644, name


def test_a_reader_that_goes_away_is_no_error():
    import subprocess
    import sys

    proc = subprocess.Popen([sys.executable, "-m", "kinedyn", "torques", "--dt", "0.0001", "--csv", "-"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.readline()  # like `| head -1`
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 0 and err == ""

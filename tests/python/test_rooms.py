"""tests/check_rooms.py: the rooms of src/dppo/ include each other as docs/design.md's table says,
and a planted include the table does not allow, a cycle, or a room without a row is found."""
import shutil
import subprocess
import sys

from conftest import ROOT

CHECK = [sys.executable, str(ROOT / "tests" / "check_rooms.py")]


def planted(tmp_path):
    shutil.copytree(ROOT / "src" / "dppo", tmp_path / "src" / "dppo")
    (tmp_path / "docs").mkdir()
    shutil.copy(ROOT / "docs" / "design.md", tmp_path / "docs" / "design.md")
    return tmp_path / "src" / "dppo"


def run(root):
    return subprocess.run(CHECK + [str(root)], capture_output=True, text=True)


def test_the_rooms_include_each_other_as_the_table_says():
    result = run(ROOT)
    assert result.returncode == 0, result.stdout
    assert "no cycle" in result.stdout


def test_evaluation_including_the_training_loop_is_found(tmp_path):
    src = planted(tmp_path)
    with open(src / "eval" / "risk_sweep.h", "a") as f:
        f.write('#include "dppo/runner/trainer.h"\n')
    result = run(tmp_path)
    assert result.returncode == 1
    assert "eval/ includes runner/, which its row does not allow: eval/risk_sweep.h" in result.stdout


def test_a_cycle_and_a_room_without_a_row_are_found(tmp_path):
    src = planted(tmp_path)
    with open(src / "util" / "files.h", "a") as f:
        f.write('#include "dppo/config/train_config.h"\n')
    (src / "extra").mkdir()
    (src / "extra" / "a.h").write_text('#include "dppo/util/files.h"\n')
    result = run(tmp_path)
    assert result.returncode == 1
    assert "a cycle of rooms" in result.stdout
    cycle_found = result.stdout
    shutil.rmtree(src / "util")
    shutil.copytree(ROOT / "src" / "dppo" / "util", src / "util")
    result = run(tmp_path)
    assert "extra/ has no row in docs/design.md's table" in result.stdout, cycle_found

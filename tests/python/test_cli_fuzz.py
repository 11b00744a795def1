"""A fuzz of the `dppo` command's numeric options: every option of every command whose help shows
a number (FLOAT, INT, UINT, lists of them), given NaN, infinities, huge, negative, empty and
non-numeric values, must end with a clean error (an exit code, not a signal) that names the
option, within 2 s of the program's CPU time (wall time on a loaded machine says little; a hang
is 30 s): before any training, any robot is built or any file written.
The options are read from each command's --help, so a new option is fuzzed without a change here."""
import re
import resource
import subprocess

import pytest

from conftest import BINARY, ROOT

SHIPPED = ROOT / "results" / "locomotion_rough" / "wang"
ROUTE = ROOT / "configs" / "routes" / "course_around.toml"
NUMERIC = re.compile(r"^\s+(--[a-z][a-z-]*)\s+\[?(FLOAT|INT|UINT)\b(.*)$")
ALWAYS_BAD = ["nan", "inf", "", "abc", "1e300"]
# options where a negative number is meaningful: a risk parameter, a velocity command
NEGATIVE_OK = {"--betas", "--command"}


def base_args(command, tmp, option):
    source = (["--run", SHIPPED] if option == "--iteration"
              else ["--checkpoint", SHIPPED / "latest.pt"])
    return {
        "train": ["--config", ROOT / "configs" / "risky_bridge_wang.toml", "--out", tmp / "run"],
        "eval": source, "config": source, "calibrate": source, "stepup": source,
        "course": source, "play": source,
        "export": source + ["--format", "onnx", "--out", tmp / "p.onnx"],
        "record": source + ["--out", tmp / "r.mp4"],
        "navigate": source + ["--route", ROUTE],
        "export-scene": ["--scene", "course", "--out", tmp / "scene.xml"],
    }[command]


COMMANDS = ["train", "eval", "config", "export", "export-scene", "play", "record", "stepup",
            "course", "navigate", "calibrate"]


def numeric_options(command):
    """(option, its help line) of each numeric option of `command`."""
    text = subprocess.run([BINARY, command, "--help"], capture_output=True, text=True,
                          check=True).stdout
    return sorted({(m.group(1), line.strip()) for line in text.splitlines()
                   if (m := NUMERIC.match(line))})


def distinct_options():
    """The first command of each distinct (option, help line): options that several commands take
    from one helper (--iteration, --threads, --seed of the trials) show the same line, validator
    included, and are fuzzed once."""
    seen = {}
    for command in COMMANDS:
        for option, line in numeric_options(command):
            seen.setdefault((option, line), command)
    return sorted((command, option) for (option, _), command in seen.items())


OPTIONS = distinct_options()
CASES = [(command, option, value) for command, option in OPTIONS
         for value in ALWAYS_BAD + ([] if option in NEGATIVE_OK else ["-1"])]


def children_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def test_every_command_has_numeric_options_to_fuzz():
    assert len(OPTIONS) >= 25 and {c for c, _ in OPTIONS} >= {"train", "eval", "stepup", "play"}


@pytest.mark.parametrize("command,option,value", CASES)
def test_a_bad_number_is_a_clean_error_naming_the_option(tmp_path, command, option, value):
    args = [BINARY, command, *map(str, base_args(command, tmp_path, option)), f"{option}={value}"]
    start = children_cpu_seconds()
    result = subprocess.run(args, capture_output=True, text=True, timeout=30,
                            env={"DISPLAY": "", "PATH": "/usr/bin:/bin"})
    elapsed = children_cpu_seconds() - start
    said = result.stdout + result.stderr
    assert result.returncode > 0, f"{' '.join(args[1:])}: exit {result.returncode}\n{said}"
    assert option.lstrip("-") in said, f"{' '.join(args[1:])}: the error does not name it\n{said}"
    assert elapsed < 2.0, f"{' '.join(args[1:])}: {elapsed:.1f} s of CPU before the error"
    assert not (tmp_path / "run" / "latest.pt").exists()

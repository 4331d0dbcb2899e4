"""Sweeps and studies from Python, read back, against the CLI's files; Ctrl-C."""

import csv
import json
import os
import signal
import threading
import time

import numpy
import pandas
import pytest

import judder
from conftest import SMALL_STUDY, SMALL_SWEEP


def roots_csv(path):
    """roots.csv parsed exactly (Python's float() of the shortest text is the same f64)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def assert_roots_equal(frame, rows):
    assert len(frame) == len(rows)
    for name in ["speed_hz", "sigma", "im", "growth_per_s", "frequency_hz"]:
        expected = numpy.array([float(r[name]) for r in rows])
        assert numpy.array_equal(frame[name].to_numpy(), expected), name
    assert list(frame["hot_spots"]) == [int(r["hot_spots"]) for r in rows]
    assert list(frame["branch"]) == [r["branch"] for r in rows]
    assert list(frame["certified"]) == [r["certified"] == "true" for r in rows]


def test_a_sweep_from_a_dict_equals_the_cli_run(cli, tmp_path, sweep_file):
    calls = []
    result = judder.sweep(SMALL_SWEEP, out=tmp_path / "py", threads=2, progress=lambda d, t: calls.append((d, t)))
    done = cli.run("sweep", sweep_file(SMALL_SWEEP), "--out", tmp_path / "cli", "--quiet")
    assert done.returncode == 0, done.stderr
    assert calls and calls[-1] == (41 * 3, 41 * 3)
    assert all(t == 123 for _, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    cli_dir = tmp_path / "cli"
    for name in ["roots.csv", "bands.json"]:
        assert (tmp_path / "py" / name).read_bytes() == (cli_dir / name).read_bytes(), name
    bands = json.loads((cli_dir / "bands.json").read_text())
    assert result.bands == bands["bands"]
    assert result.summary["counts"] == json.loads((cli_dir / "summary.json").read_text())["counts"]
    assert isinstance(result.roots, pandas.DataFrame)
    assert_roots_equal(result.roots, roots_csv(cli_dir / "roots.csv"))
    again = judder.read(cli_dir)
    assert_roots_equal(again.roots, roots_csv(cli_dir / "roots.csv"))
    assert list(again.critical_speeds.columns) == ["hot_spots", "branch", "from_hz", "to_hz"]
    assert (again.peaks["growth_per_s"] > 0).any()


def test_a_sweep_file_path_and_the_directory_reader(cli, tmp_path, sweep_file):
    path = sweep_file(SMALL_SWEEP)
    result = judder.sweep(path, out=tmp_path / "out")
    assert result.path == tmp_path / "out"
    assert "sweep" in repr(result)
    assert len(result.roots) == len(roots_csv(tmp_path / "out" / "roots.csv"))


def test_a_study_reads_back_as_the_cli_wrote_it(cli, tmp_path, sweep_file):
    result = judder.sweep(SMALL_STUDY, out=tmp_path / "py")
    done = cli.run("sweep", sweep_file(SMALL_STUDY), "--out", tmp_path / "cli", "--quiet")
    assert done.returncode == 0, done.stderr
    for name in ["study.csv", "worst.csv", "sets/0000/roots.csv", "sets/0001/bands.json"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert result.is_study and len(result.sets) == 2
    assert result.study["name"] == "small-study"
    assert result.columns == ["mechanical.ki"]
    assert {row["mechanical.ki"] for row in result.bands} == {1.5e6, 2.5e6}
    roots = result.roots
    assert set(roots["set"]) == {0, 1}
    for index in range(2):
        part = roots[roots["set"] == index].reset_index(drop=True)
        assert_roots_equal(part, roots_csv(tmp_path / "cli" / "sets" / f"{index:04}" / "roots.csv"))


def test_sweep_errors_carry_the_cli_message(cli, tmp_path, sweep_file):
    bad = dict(SMALL_SWEEP, hot_spots={"from": 0, "to": 3})
    with pytest.raises(judder.JudderError) as raised:
        judder.sweep(bad, out=tmp_path / "py")
    message = cli.error("sweep", sweep_file(bad), "--out", tmp_path / "cli", "--quiet")
    # The CLI names the file, Python the dict; the rest is the same.
    assert str(raised.value).split(":", 1)[1] == message.split(":", 1)[1]
    with pytest.raises(judder.JudderError) as raised:
        judder.sweep(SMALL_SWEEP, out=tmp_path / "py", max_cells=10)
    assert str(raised.value) == cli.error(
        "sweep", sweep_file(SMALL_SWEEP), "--out", tmp_path / "py", "--max-cells", "10", "--quiet"
    )
    with pytest.raises(judder.JudderError):
        judder.read(tmp_path / "nothing-here")


def test_an_exception_in_the_progress_callback_stops_the_sweep(tmp_path):
    def progress(done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        judder.sweep(SMALL_SWEEP, out=tmp_path / "py", progress=progress)


#: Big enough to take a few seconds on two cores (the paper grid: about 2 s
#: in a release build, more in the tests' dev build), so that the SIGINT
#: sent after 0.5 s lands while units are being computed.
SLOW_SWEEP = {
    "name": "slow",
    "speed_hz": {"from": 10.0, "to": 100.0, "step": 0.01},
    "hot_spots": {"from": 1, "to": 30},
}


def interrupt_at_first_checkpoint(out, stop):
    """Ctrl-C (SIGINT to this process) as soon as a unit's checkpoint is in
    out/.partial: mid-sweep however fast the machine (the paper sweep takes
    a fraction of a second, its 141 units a few milliseconds each)."""
    while not stop.is_set():
        if any((out / ".partial").glob("unit-*.ckpt")):
            os.kill(os.getpid(), signal.SIGINT)
            return
        time.sleep(0.0005)


def test_ctrl_c_interrupts_a_sweep_cleanly_and_it_resumes(tmp_path):
    out = tmp_path / "slow"
    stop = threading.Event()
    watcher = threading.Thread(target=interrupt_at_first_checkpoint, args=(out, stop))
    started = time.monotonic()
    watcher.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            judder.sweep(SLOW_SWEEP, out=out, threads=2)
    finally:
        stop.set()
        watcher.join()
    stopped = time.monotonic() - started
    assert stopped < 5, stopped
    checkpoints = list((out / ".partial").glob("*"))
    assert checkpoints, "finished units are kept"
    assert not (out / "roots.csv").exists()
    with pytest.raises(judder.JudderError, match="resume"):
        judder.sweep(SLOW_SWEEP, out=out, threads=2)
    result = judder.sweep(SLOW_SWEEP, out=out, threads=2, resume=True)
    assert result.summary["run"]["resumed_units"] > 0
    assert len(result.roots) > 0

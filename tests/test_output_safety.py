"""Output sets under races and signals: exactly one of two writers wins, an interrupted command exits 130/143
promptly and leaves the complete old set or the complete new set, and what a killed writer leaves is cleaned up
(or completed) by the next one. Real subprocesses, as a user or a batch scheduler runs them."""

import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from cablebot_cli.errors import InputError
from cablebot_cli.interrupts import Interrupted, handling_interrupts
from cablebot_cli.output_set import STAGING_PREFIX, OutputSet, clean_debris
from cablebot_cli.results import read_result
from cablebot_cli.summary import read_summary_csv

REPOSITORY = Path(__file__).resolve().parents[1]
CIRCLE = str(REPOSITORY / "scenarios" / "icasbot_circle.yaml")
SHORT = ["--set", "trajectory.duration=0.5", "--set", "trajectory.radius=0.000195", "--set", "simulation.time_step=0.002"]
"""Half a second of the circle; the radius scaled by (0.5/8)² keeps its accelerations and positive tensions."""
LONG = ["--set", "trajectory.duration=150"]  # about 1 s of kernel time, then a 150 MB recording to write


def cablebot(*arguments: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "cablebot_cli", *arguments], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def debris(directory: Path) -> list[str]:
    return sorted(entry.name for entry in directory.iterdir() if entry.name.startswith("."))


def assert_consistent_set(result_path: Path) -> None:
    """The HDF5 file and its CSV table come from the same run."""
    stored = {row.quantity: row.value for row in read_result(result_path).summary()}
    tabled = {row.quantity: row.value for row in read_summary_csv(result_path.with_name(result_path.stem + ".summary.csv"))}
    assert stored.keys() == tabled.keys()
    for quantity, value in stored.items():
        if quantity != "wall time":
            assert tabled[quantity] == value or (value != value and tabled[quantity] != tabled[quantity]), quantity


def wait_for(condition, timeout_s: float = 60.0) -> None:
    deadline = time.perf_counter() + timeout_s
    while not condition():
        assert time.perf_counter() < deadline, "timed out"
        time.sleep(0.005)


def staging_directories(directory: Path) -> list[Path]:
    return list(directory.glob(f"{STAGING_PREFIX}*"))


def staged(directory: Path, name: str) -> bool:
    return any((staging / name).exists() for staging in staging_directories(directory))


@pytest.fixture(scope="module")
def old_set(tmp_path_factory) -> Path:
    """A short run's complete output set, made once; tests copy it."""
    directory = tmp_path_factory.mktemp("old")
    first = cablebot("simulate", CIRCLE, *SHORT, "-o", str(directory / "run.h5"), "-q")
    assert first.wait(timeout=120) == 0, first.stderr.read()
    return directory


def copy_of(old_set: Path, tmp_path: Path) -> Path:
    for name in ("run.h5", "run.summary.csv", "run.summary.md"):
        shutil.copy2(old_set / name, tmp_path / name)
    return tmp_path / "run.h5"


def test_two_writers_without_force_exactly_one_wins(tmp_path):
    for attempt in range(2):
        target = tmp_path / f"race{attempt}.h5"
        writers = [
            cablebot("simulate", CIRCLE, *SHORT, "--set", f"payload.mass={mass}", "-o", str(target), "-q")
            for mass in (0.0, 0.5)
        ]
        outcomes = [(writer.wait(timeout=120), writer.stderr.read()) for writer in writers]
        assert sorted(code for code, _ in outcomes) == [0, 2], outcomes
        assert "refusing to overwrite" in next(text for code, text in outcomes if code == 2)
        assert_consistent_set(target)
    assert debris(tmp_path) == []


def test_threads_committing_one_target_one_wins_the_others_touch_nothing(tmp_path):
    target = tmp_path / "one.txt"
    results: list[str] = []

    def write(text: str) -> None:
        try:
            with OutputSet(tmp_path, expected=[], force=False) as output:
                output.staged(target).write_text(text, encoding="utf-8")
                output.staged(tmp_path / "one.csv").write_text(text, encoding="utf-8")
            results.append("won")
        except InputError:
            results.append("refused")

    threads = [threading.Thread(target=write, args=(f"writer {number}",)) for number in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert sorted(results) == ["refused"] * 7 + ["won"]
    assert target.read_text(encoding="utf-8") == (tmp_path / "one.csv").read_text(encoding="utf-8")
    assert debris(tmp_path) == []


MOMENTS = {
    "starting": lambda directory: time.sleep(0.3) or True,  # imports, loading, checks
    "integrating": lambda directory: bool(staging_directories(directory)),
    "writing the HDF5 file": lambda directory: staged(directory, "run.h5"),
    "writing the tables": lambda directory: staged(directory, "run.summary.csv"),
}


@pytest.mark.parametrize(
    ("sent", "moment"),
    [(signal.SIGINT, "starting"), (signal.SIGTERM, "starting"), (signal.SIGINT, "integrating"),
     (signal.SIGTERM, "integrating"), (signal.SIGINT, "writing the HDF5 file"),
     (signal.SIGTERM, "writing the HDF5 file"), (signal.SIGTERM, "writing the tables")],
)
def test_a_signal_ends_the_command_promptly_and_keeps_the_old_set(tmp_path, old_set, sent, moment):
    target = copy_of(old_set, tmp_path)
    before = read_result(target).attrs["created_utc"]

    command = cablebot("simulate", CIRCLE, *LONG, "-o", str(target), "--force", "-q")
    wait_for(lambda: MOMENTS[moment](tmp_path) or command.poll() is not None)
    command.send_signal(sent)
    sent_at = time.perf_counter()
    code = command.wait(timeout=60)
    message = command.stderr.read()
    if moment == "writing the tables" and code == 0:
        pytest.skip("the tables were written before the signal arrived")  # a race the test cannot pin down
    assert code == {signal.SIGINT: 130, signal.SIGTERM: 143}[sent], message
    assert time.perf_counter() - sent_at < 3.0
    assert message.count("\n") == 1 and f"interrupted by {sent.name}" in message, message
    assert "Traceback" not in message and "Exception ignored" not in message
    now = read_result(target).attrs["created_utc"]
    assert now == before or "written completely" in message
    assert_consistent_set(target)
    assert debris(tmp_path) == []


def test_a_signal_that_reaches_another_thread_waits_for_the_renames(tmp_path):
    """The commit blocks the signals in its own thread; a SIGTERM the kernel hands to another thread still runs
    its handler in the main thread, which must not interrupt the renames (the set would be half old, half new)."""
    staged = []
    parked = threading.Event()
    bystander = threading.Thread(target=parked.wait, daemon=True)  # like a kernel or progress thread
    bystander.start()
    try:
        with handling_interrupts(), pytest.raises(Interrupted) as interruption:
            with OutputSet(tmp_path, expected=[tmp_path / "run.summary.csv", tmp_path / "run.h5"]) as files:
                for name in ("run.summary.csv", "run.h5"):
                    files.staged(tmp_path / name).write_text(name, encoding="utf-8")
                real_replace = os.replace

                def replace_after_a_signal(source, target):
                    os.kill(os.getpid(), signal.SIGTERM)  # delivered to the bystander: the committer blocks it
                    time.sleep(0.05)  # time for the handler to run, were it going to
                    real_replace(source, target)
                    staged.append(Path(target).name)

                os.replace = replace_after_a_signal
                try:
                    files.commit()
                finally:
                    os.replace = real_replace
    finally:
        parked.set()
    assert interruption.value.signal == signal.SIGTERM
    assert staged == ["run.summary.csv", "run.h5"]  # both renames ran before the interruption took effect
    assert (tmp_path / "run.h5").read_text(encoding="utf-8") == "run.h5"
    assert debris(tmp_path) == []


def test_a_signal_wrapped_in_a_library_error_is_still_the_interruption():
    """pydantic-core reports an `Interrupted` raised while it builds a validator as a `SchemaError` (the CI run of
    fa45c9c ended a SIGTERM'd command as an internal error that way); the stand-in wraps it the same way."""

    def build_a_validator() -> None:
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(1.0)  # the handler raises here, in the main thread
        except Interrupted as interruption:
            raise RuntimeError(f"Error building validator: {interruption}") from interruption

    with pytest.raises(Interrupted) as interruption, handling_interrupts():
        build_a_validator()
    assert interruption.value.signal == signal.SIGTERM
    assert isinstance(interruption.value.__cause__, RuntimeError)


def test_an_error_without_a_signal_leaves_the_handlers_unchanged():
    """Without a signal an error passes through as itself, and the handlers the block found are back after it."""
    before = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    with pytest.raises(ValueError, match="a plain error") as raised, handling_interrupts():
        assert signal.getsignal(signal.SIGTERM) is not before[signal.SIGTERM]
        raise ValueError("a plain error")
    assert raised.type is ValueError and raised.value.__cause__ is None
    assert {number: signal.getsignal(number) for number in before} == before


def test_sigkill_leaves_a_staging_directory_that_the_next_run_removes(tmp_path, old_set):
    target = copy_of(old_set, tmp_path)
    before = read_result(target).attrs["created_utc"]
    command = cablebot("simulate", CIRCLE, *LONG, "-o", str(target), "--force", "-q")
    wait_for(lambda: staged(tmp_path, "run.h5"))
    command.kill()
    command.wait(timeout=30)
    assert read_result(target).attrs["created_utc"] == before
    assert_consistent_set(target)
    assert len(staging_directories(tmp_path)) == 1

    again = cablebot("simulate", CIRCLE, *SHORT, "-o", str(tmp_path / "other.h5"), "-q")
    assert again.wait(timeout=120) == 0, again.stderr.read()
    assert debris(tmp_path) == []


def _dead_pid() -> int:
    process = subprocess.Popen([sys.executable, "-c", "pass"])
    process.wait()
    return process.pid


def test_a_commit_cut_short_is_completed_by_the_next_writer(tmp_path):
    """A writer killed between its renames left a COMMIT list: the next writer rolls the set forward."""
    staging = tmp_path / f"{STAGING_PREFIX}{_dead_pid()}-abc"
    staging.mkdir()
    (staging / "run.summary.csv").write_text("new table", encoding="utf-8")
    (staging / "run.h5").write_text("new data", encoding="utf-8")
    (staging / "COMMIT").write_text("run.summary.csv\nrun.h5\n", encoding="utf-8")
    (tmp_path / "run.summary.csv").write_text("old table", encoding="utf-8")
    legacy = tmp_path / f".run.h5.tmp-{_dead_pid()}"
    legacy.write_text("half", encoding="utf-8")

    clean_debris(tmp_path)

    assert (tmp_path / "run.summary.csv").read_text(encoding="utf-8") == "new table"
    assert (tmp_path / "run.h5").read_text(encoding="utf-8") == "new data"
    assert debris(tmp_path) == []


def test_staging_of_a_live_process_is_left_alone(tmp_path):
    staging = tmp_path / f"{STAGING_PREFIX}{os.getpid()}-live"
    staging.mkdir()
    clean_debris(tmp_path)
    assert staging.is_dir()


def test_a_discarded_set_removes_the_directories_it_created(tmp_path):
    target = tmp_path / "new" / "deeper" / "run.h5"
    with pytest.raises(RuntimeError):
        with OutputSet(target.parent, expected=[target]) as output:
            output.staged(target).write_text("partial", encoding="utf-8")
            raise RuntimeError("the computation failed")
    assert list(tmp_path.iterdir()) == []


def test_a_directory_the_file_system_refuses_to_write_is_an_input_error_that_leaves_nothing(tmp_path, monkeypatch):
    """The permission bits may allow a write that the file system refuses (a pseudo or read-only file system, as
    root): the staging directory cannot be made. That is the user's output path, not an internal error."""
    target = tmp_path / "new" / "run.h5"

    def refuse(**arguments):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr("cablebot_cli.output_set.tempfile.mkdtemp", refuse)
    with pytest.raises(InputError, match=r"new: cannot write the output files there \(Operation not permitted\)"):
        with OutputSet(target.parent, expected=[target]):
            raise AssertionError("the set must not open")
    assert list(tmp_path.iterdir()) == []


def test_the_resume_and_force_rules_of_a_study_output(tmp_path):
    """`refuse_unless_resumable`, which `cablebot sweep` and `cablebot tune` share: with an interrupted run's
    record, --force alone discards it, no flag refuses naming both, --resume goes on; without one, --resume
    refuses a complete study, and outputs are refused unless --force; a directory is no study file."""
    from cablebot_cli.files import refuse_unless_resumable

    target, table, record = tmp_path / "study.h5", tmp_path / "study.csv", tmp_path / ".study.h5.parts"
    discarded = []

    def discard() -> None:
        discarded.append(True)
        record.rmdir()

    def check(resume: bool, force: bool, outputs=(target, table)) -> None:
        refuse_unless_resumable(
            list(outputs), record, resume=resume, force=force, discard_progress=discard,
            file_noun="study", run_noun="study", progress_holds="partial results", resuming_does="go on",
        )

    record.mkdir()
    with pytest.raises(InputError) as refused:
        check(resume=False, force=False)
    assert str(refused.value) == (f"{record}: partial results to {target} exist; pass --resume to go on, or --force "
                                  "to start again")
    check(resume=True, force=False)
    check(resume=True, force=True)
    assert discarded == []
    check(resume=False, force=True)
    assert discarded == [True] and not record.exists()

    check(resume=True, force=False)  # nothing written yet: a resume starts the study
    target.write_bytes(b"done")
    with pytest.raises(InputError, match=f"^{target}: the study is complete, there is nothing to resume; pass --force"):
        check(resume=True, force=False)
    with pytest.raises(InputError, match="refusing to overwrite existing output: .*study.h5"):
        check(resume=False, force=False)
    target.unlink()
    table.write_text("quantity\n")
    with pytest.raises(InputError, match="refusing to overwrite existing output: .*study.csv"):
        check(resume=False, force=False)
    check(resume=False, force=True)
    with pytest.raises(InputError, match="is a directory; expected a study file name"):
        check(resume=False, force=True, outputs=(tmp_path, table))
    assert discarded == [True]

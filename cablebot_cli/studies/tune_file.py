"""The tune file: the HDF5 record of a gain search, its CSV twin, the best scenario, and the evaluation record.

While a search runs, every finished evaluation is appended as one JSON line to `.<name>.evaluations.jsonl`
beside the output (flushed and fsynced, the first line naming the search's fingerprint); a line cut short by a
kill is ignored, so an evaluation is recorded whole or not at all, and `--resume` serves the recorded ones.
When the search ends the output set is written and the record removed:

* `<stem>.h5` (`kind` "tune", `layout_version` 1): root attributes `tune_name`, `tune_text` (the tune file as
  written), `tune_json` (its validated description), `tune_sha256`, `scenario_yaml` (the resolved base),
  `best_scenario_yaml`, `start_dlcc` and `best_dlcc` [kg], `best_evaluation` (row of the best), `stop_reason`,
  `evaluation_count`, `generation_count`, `wall_seconds` and software versions; `parameters/` with one row per
  parameter: `name`, `fields` (JSON list), `low`, `high`, `scale`, `start`, `best`; `evaluations/<column>`,
  one dataset per column (attributes `name`, `units`): `evaluation`, `generation` (−1: the start gains),
  each parameter by name, `DLCC` [kg], `outcome`, `binding constraint`, `binding index` (1-based motor, cable or
  DOF, 0 when none), `binding time` [s], `secondary` [m], `cost`, `message`, `wall time` [s];
* `<stem>.csv`: the evaluations table with `name [unit]` headers;
* `<stem>.best.yaml`: the base scenario with the best gains, ready for `cablebot dlcc`.
"""

from __future__ import annotations

import csv
import io
import json
import os
from dataclasses import asdict
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING, Any

import h5py
import numpy as np

from cablebot_cli import __version__
from cablebot_cli.errors import InputError
from cablebot_cli.files import StrPath
from cablebot_cli.output_set import OutputSet
from cablebot_cli.provenance import software_versions
from cablebot_cli.results import file_kind
from cablebot_cli.scenario import Scenario
from cablebot_cli.studies.tune_description import Tuning

if TYPE_CHECKING:
    from cablebot_cli.studies.tune import Evaluation, TuneResult

TUNE_KIND = "tune"
TUNE_LAYOUT_VERSION = 1


def csv_path(tune_path: StrPath) -> Path:
    path = Path(tune_path)
    return path.with_name(f"{path.stem}.csv")


def best_scenario_path(tune_path: StrPath) -> Path:
    """`<stem>.best.yaml` beside the tune file."""
    path = Path(tune_path)
    return path.with_name(f"{path.stem}.best.yaml")


def record_path(tune_path: StrPath) -> Path:
    """The hidden evaluation record of a search to `tune_path`."""
    path = Path(tune_path)
    return path.with_name(f".{path.name}.evaluations.jsonl")


def is_tune_file(path: StrPath) -> bool:
    """Whether `path` is an HDF5 file of kind "tune"."""
    return file_kind(path) == TUNE_KIND


class EvaluationRecord:
    """Append-only JSON-lines record of finished evaluations, keyed by the exact parameter vector."""

    def __init__(self, path: Path, fingerprint: str) -> None:
        self.path = path
        self.fingerprint = fingerprint

    def read(self) -> dict[str, Evaluation]:
        """The recorded evaluations (none when there is no record); InputError when it belongs to another search."""
        from cablebot_cli.studies.tune import Evaluation

        if not self.path.exists():
            return {}
        lines = self.path.read_text(encoding="utf-8").splitlines()
        header = _json_or_none(lines[0]) if lines else None
        if not header or header.get("fingerprint") != self.fingerprint:
            raise InputError(
                f"{self.path}: the record belongs to another search (the tune file or its base scenario changed); "
                "pass --force to start again"
            )
        known = {}
        for line in lines[1:]:
            data = _json_or_none(line)
            if data is None:
                continue  # cut short by a kill: that evaluation is computed again
            data["values"] = tuple(data["values"])
            evaluation = Evaluation(**data)
            known[evaluation.key] = evaluation
        return known

    def append(self, evaluations: list[Evaluation]) -> None:
        """Add finished evaluations, durably (a kill after this returns loses none of them)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        new = not self.path.exists()
        with open(self.path, "a", encoding="utf-8") as stream:
            if new:
                stream.write(json.dumps({"fingerprint": self.fingerprint}) + "\n")
            for evaluation in evaluations:
                stream.write(json.dumps(asdict(evaluation)) + "\n")
            stream.flush()
            os.fsync(stream.fileno())

    def remove(self) -> None:
        self.path.unlink(missing_ok=True)


def _json_or_none(line: str) -> Any:
    try:
        return json.loads(line)
    except json.JSONDecodeError:
        return None


def best_scenario(tuning: Tuning, best: Evaluation) -> Scenario:
    """The base scenario with the best gains, named `<tune name>_best`."""
    overrides = [*tuning.overrides(best.values), f"name={json.dumps(tuning.description.name + '_best')}"]
    return Scenario.from_yaml(tuning.base_yaml, "the best scenario", overrides)


def evaluation_columns(tuning: Tuning, result: TuneResult) -> list[tuple[str, str, np.ndarray]]:
    """The evaluations table: (name, unit, values) per column, one row per distinct evaluation in asked order."""
    rows = result.evaluations
    columns: list[tuple[str, str, np.ndarray]] = [
        ("evaluation", "", np.arange(len(rows), dtype=np.int64)),
        ("generation", "", np.array([generation for generation, _ in rows], dtype=np.int64)),
    ]
    for number, parameter in enumerate(tuning.parameters):
        columns.append((parameter.label, "", np.array([evaluation.values[number] for _, evaluation in rows])))
    figures = (
        ("DLCC", "kg", lambda evaluation: evaluation.dlcc, float),
        ("outcome", "", lambda evaluation: evaluation.outcome, object),
        ("binding constraint", "", lambda evaluation: evaluation.binding, object),
        ("binding index", "", lambda evaluation: evaluation.binding_index + 1, np.int64),
        ("binding time", "s", lambda evaluation: evaluation.binding_time, float),
        ("secondary", "m", lambda evaluation: evaluation.secondary, float),
        ("cost", "", lambda evaluation: evaluation.cost, float),
        ("message", "", lambda evaluation: evaluation.message, object),
        ("wall time", "s", lambda evaluation: evaluation.wall_time, float),
    )
    for name, unit, value_of, dtype in figures:
        columns.append((name, unit, np.array([value_of(evaluation) for _, evaluation in rows], dtype=dtype)))
    return columns


def write_tune(target: Path, tuning: Tuning, result: TuneResult, *, force: bool) -> None:
    """Write the tune file, its CSV and the best scenario as one output set."""
    columns = evaluation_columns(tuning, result)
    best = best_scenario(tuning, result.best)
    best_row = next(number for number, (_, evaluation) in enumerate(result.evaluations) if evaluation is result.best)
    outputs = [target, csv_path(target), best_scenario_path(target)]
    with OutputSet(target.parent, expected=outputs, force=force) as output:
        best_text = _best_header(tuning, result) + best.to_yaml()
        best_scenario_path(output.staged(target)).write_text(best_text, encoding="utf-8")
        csv_path(output.staged(target)).write_text(_csv_text(columns), encoding="utf-8")
        with h5py.File(output.staged(target), "w", track_order=True) as file:
            attributes = {
                "cablebot_version": __version__,
                "created_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
                "kind": TUNE_KIND,
                "layout_version": np.int64(TUNE_LAYOUT_VERSION),
                "tune_name": tuning.description.name,
                "tune_text": tuning.text,
                "tune_json": tuning.description.model_dump_json(),
                "tune_sha256": tuning.fingerprint(),
                "scenario_yaml": tuning.base_yaml,
                "best_scenario_yaml": best.to_yaml(),
                "start_dlcc": result.start.dlcc,
                "best_dlcc": result.best.dlcc,
                "best_evaluation": np.int64(best_row),
                "stop_reason": result.stop_reason,
                "evaluation_count": np.int64(len(result.evaluations)),
                "generation_count": np.int64(max(generation for generation, _ in result.evaluations) + 1),
                "wall_seconds": result.wall_seconds,
                **software_versions(),
            }
            for name, value in attributes.items():
                file.attrs[name] = value
            parameters = file.create_group("parameters", track_order=True)
            parameters["name"] = np.array([parameter.label for parameter in tuning.parameters], dtype=h5py.string_dtype())
            parameters["fields"] = np.array([json.dumps(parameter.fields) for parameter in tuning.parameters], dtype=h5py.string_dtype())
            parameters["low"] = np.array([parameter.bounds[0] for parameter in tuning.parameters])
            parameters["high"] = np.array([parameter.bounds[1] for parameter in tuning.parameters])
            parameters["scale"] = np.array([parameter.scale for parameter in tuning.parameters], dtype=h5py.string_dtype())
            parameters["start"] = np.array(tuning.start)
            parameters["best"] = np.array(result.best.values)
            table = file.create_group("evaluations", track_order=True)
            for name, unit, values in columns:
                dataset = table.create_dataset(
                    name, data=values.astype(h5py.string_dtype()) if values.dtype == object else values
                )
                dataset.attrs["name"] = name
                dataset.attrs["units"] = unit


def _best_header(tuning: Tuning, result: TuneResult) -> str:
    lines = [
        f"Best gains of the tuning study {tuning.description.name!r} ({tuning.path.name}): DLCC {result.best.dlcc:.6g} kg",
        f"(binding: {result.best.binding}), against {result.start.dlcc:.6g} kg with the start gains.",
        "Searched: " + ", ".join(f"{parameter.label} = {value:.6g}" for parameter, value in zip(tuning.parameters, result.best.values)),
        "`cablebot dlcc` on this file reproduces the DLCC.",
    ]
    return "".join(f"# {line}\n" for line in lines)


def _csv_text(columns: list[tuple[str, str, np.ndarray]]) -> str:
    stream = io.StringIO()
    writer = csv.writer(stream, lineterminator="\n")
    writer.writerow([f"{name} [{unit}]" if unit else name for name, unit, _ in columns])
    for row in zip(*(values for _, _, values in columns)):
        writer.writerow([repr(float(value)) if isinstance(value, (float, np.floating)) else value for value in row])
    return stream.getvalue()


def read_tune_file(path: StrPath) -> dict[str, Any]:
    """A tune file read back: its root attributes (`attrs`), `parameters` (name → array) and `evaluations`
    (column → array; text decoded). InputError when it is not a complete tune file."""
    source = Path(path)
    if not is_tune_file(source):
        raise InputError(f"{source}: not a cablebot tune file")
    with h5py.File(source, "r") as file:
        try:
            def decoded(dataset: h5py.Dataset) -> np.ndarray:
                return dataset.asstr()[()] if h5py.check_string_dtype(dataset.dtype) else dataset[()]

            return {
                "attrs": dict(file.attrs),
                "parameters": {name: decoded(file["parameters"][name]) for name in file["parameters"]},
                "evaluations": {name: decoded(file["evaluations"][name]) for name in file["evaluations"]},
            }
        except KeyError as error:
            raise InputError(f"{source}: incomplete tune file: {error}") from None


def best_so_far(dlcc: np.ndarray) -> np.ndarray:
    """The running maximum of the DLCC over the evaluations in asked order [kg]."""
    return np.maximum.accumulate(np.where(np.isfinite(dlcc), dlcc, 0.0)) if dlcc.size else dlcc


"""cablebot: closed-loop optimal sliding-mode simulation and DLCC search for cable-suspended robots.

The public API is loaded on first use, so that `import cablebot_cli` (and `cablebot --help`) stays light:

* `load_scenario(path, overrides=())` → a validated `Scenario` (`cablebot_cli.scenario`);
* `simulate(scenario, record=True)` → a `Run` (`cablebot_cli.simulator`);
* `prepare(scenario)` and `run_payloads(prepared, payload_masses, record=...)` → one `Run` per payload, in one
  batched kernel call (`cablebot_cli.simulator`);
* `find_dlcc(scenario, progress=None)` → a `DlccResult` (`cablebot_cli.dlcc`);
* `design_gains(controller)` → a `GainSet` (`cablebot_cli.controllers.design`);
* `read_result(path)` → a `ResultFile` (`cablebot_cli.results`);
* `read_study(path, as_dataset=False)` → a study's table as a pandas DataFrame, or an xarray Dataset
  (`cablebot_cli.studies.study_file`);
* `InputError`, what every refusal of bad input raises, and its kind for scenarios, `ScenarioError`.
"""

from importlib import import_module

__version__ = "0.1.0"

_PUBLIC_API = {
    "load_scenario": "cablebot_cli.scenario",
    "simulate": "cablebot_cli.simulator",
    "prepare": "cablebot_cli.simulator",
    "run_payloads": "cablebot_cli.simulator",
    "find_dlcc": "cablebot_cli.dlcc",
    "design_gains": "cablebot_cli.controllers.design",
    "read_result": "cablebot_cli.results",
    "read_study": "cablebot_cli.studies.study_file",
    "InputError": "cablebot_cli.errors",
    "ScenarioError": "cablebot_cli.scenario.errors",
}

__all__ = ["__version__", *_PUBLIC_API]


def __getattr__(name: str) -> object:
    if name in _PUBLIC_API:
        return getattr(import_module(_PUBLIC_API[name]), name)
    raise AttributeError(f"module 'cablebot_cli' has no attribute {name!r}")

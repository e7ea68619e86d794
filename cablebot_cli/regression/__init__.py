"""Regression runs (`cablebot check`): re-run scenarios and compare their summary figures with committed baselines.

A baseline is one YAML file per scenario, `<baseline dir>/<scenario file stem>.yaml`, written by
`update_baselines` (`cablebot check --update`) and meant to be read and diffed by people:

    simulate:
      status: {value: completed, unit: ''}
      max position error: {value: 1.2038863132574348e-07, unit: m, rel: 1.0e-06, abs: 1.0e-09}
    dlcc:
      DLCC: {value: 2.918, unit: kg, rel: 1.0e-06, abs: 1.0e-08}

Top-level keys are the commands whose figures the scenario has (`simulate` always; `dlcc` when the scenario
has a `dlcc:` section). Each figure holds its `value`, its `unit`, and for a number its tolerance: it holds
when |now − value| ≤ max(abs, rel·|value|) (either key may be omitted, meaning 0). A figure without a
tolerance — text, a flag, a count — must be equal; NaN equals NaN. `UNCOMPARED_FIGURES` (`wall time`) are
neither written nor compared.

Default tolerances (`default_tolerance`): the same machine gives bitwise-identical figures, but another CPU of
the same kind may round differently, so a float gets `rel: 1e-6` with an absolute floor of 1e-8 of a typical
magnitude of its unit on the ICaSbot (`ABSOLUTE_FLOORS`: 1e-9 m for errors near zero, 1e-6 N for tensions …).
`update_baselines` keeps the tolerances a baseline already has: a person may have edited them.

Scenarios run in parallel worker processes (`jobs`); reports are always in scenario order.

The modules, by job: `baseline_file` (what a baseline holds and how a figure compares with it, the default
tolerances, reading and writing the YAML), `checking` (computing the figures of scenarios, checking them against
their baselines and updating the baselines) and `report_text` (the progress lines and the reports as text); each
uses only the ones before it.
"""

from cablebot_cli.regression.baseline_file import (
    BaselineFigure,
    Tolerance,
    baseline_path,
    default_tolerance,
    read_baseline,
)
from cablebot_cli.regression.checking import (
    DEFAULT_BASELINE_DIRECTORY,
    UNCOMPARED_FIGURES,
    check_scenarios,
    shipped_scenarios,
    update_baselines,
)
from cablebot_cli.regression.report_text import format_check_report, format_progress, format_update_report

__all__ = [
    "DEFAULT_BASELINE_DIRECTORY",
    "UNCOMPARED_FIGURES",
    "BaselineFigure",
    "Tolerance",
    "baseline_path",
    "check_scenarios",
    "default_tolerance",
    "format_check_report",
    "format_progress",
    "format_update_report",
    "read_baseline",
    "shipped_scenarios",
    "update_baselines",
]

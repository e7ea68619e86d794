"""Which summary figures of a study get a picture: those that vary across its points by more than round-off."""

import numpy as np

from cablebot_cli.studies.figures import ROUND_OFF, _varying_figures
from cablebot_cli.studies.study_file import Column


def figure(name: str, values: list) -> Column:
    return Column(name=name, unit="m", role="figure", values=np.array(values))


def test_figures_that_differ_only_in_their_last_bits_are_not_drawn_as_varying():
    rms = 1.2934907121060347e-08
    columns = [
        figure("last bits", [rms, np.nextafter(rms, 1.0), np.nextafter(np.nextafter(rms, 1.0), 1.0)]),
        figure("small but real", [1e-8, 1.1e-8, 1.2e-8]),
        figure("equal", [0.5, 0.5, 0.5]),
        figure("one finite value", [np.nan, 2.0, np.nan]),
        figure("varies", [0.1, np.inf, 0.3]),
        Column(name="payload.mass", unit="kg", role="parameter", values=np.array([0.0, 1.0, 2.0])),
    ]
    assert [column.name for column in _varying_figures(columns)] == ["small but real", "varies"]
    spread = 10 * ROUND_OFF * 0.5
    assert [column.name for column in _varying_figures([figure("just above", [0.5, 0.5 + spread])])] == ["just above"]

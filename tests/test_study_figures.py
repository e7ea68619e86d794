"""Which summary figures of a study get a picture: those that vary across its points by more than round-off."""

import numpy as np
import pytest

from cablebot_cli.studies.figures import ROUND_OFF, _varying_figures, _wilson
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


def test_panels_label_their_ticks_with_the_values_not_an_offset(tmp_path):
    """A figure that varies in its sixth digit (a torque ratio 0.8656596 … 0.8656608) is labelled with those
    values; matplotlib's default would show 0.0 … 1.2 and an offset "+8.656e-1" that crowds the panel's title."""
    pytest.importorskip("matplotlib")
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from cablebot_cli.results import ResultFile
    from cablebot_cli.studies.figures import _figure_against_axis, _figure_histograms

    ratio = figure("motor 6 peak torque / envelope", [0.8656596, 0.8656602, 0.8656608])
    axis = Column(name="controller.gains.position_weight.2", unit="", role="parameter",
                  values=np.array([10.0, 30.0, 50.0]))
    footer = ResultFile(tmp_path / "study.h5", {"kind": "study"}, {}, {}, {})
    statuses = np.array(["completed"] * 3)
    against = _figure_against_axis(footer, axis, [ratio])
    histograms = _figure_histograms(footer, [ratio], statuses)
    for drawn, ticks_of in ((against, lambda axes: axes.yaxis), (histograms, lambda axes: axes.xaxis)):
        FigureCanvasAgg(drawn).draw()
        ticks = ticks_of(drawn.axes[0])
        assert ticks.get_offset_text().get_text() == ""
        labels = [float(label.get_text()) for label in ticks.get_ticklabels() if label.get_text()]
        assert labels and all(0.86565 < label < 0.86567 for label in labels)


def test_histograms_leave_out_the_points_that_diverged_and_say_so(tmp_path):
    """A diverged run's figures (a tension of −884 N as the platform tumbles) would set every panel's range; the
    histograms count only the others, and the title says how many are left out."""
    pytest.importorskip("matplotlib")
    from cablebot_cli.results import ResultFile
    from cablebot_cli.studies.figures import _figure_histograms

    tension = figure("cable 1 min tension", [6.2, 5.9, -883.8, 7.1])
    end_time = figure("end time", [8.0, 8.0, 0.9, 8.0])  # varies only through the diverged point: no panel
    statuses = np.array(["completed", "min_tension", "orientation_singular", "completed"])
    footer = ResultFile(tmp_path / "study.h5", {"kind": "study"}, {}, {}, {})
    drawn = _figure_histograms(footer, [tension, end_time], statuses)
    assert [axes.get_title() for axes in drawn.axes] == ["cable 1 min tension [m]"]
    counts, edges = np.histogram([6.2, 5.9, 7.1], bins=30)
    bars = drawn.axes[0].patches
    assert [bar.get_height() for bar in bars] == list(counts)
    assert bars[0].get_x() == edges[0] and "(1 diverged point left out)" in drawn.get_suptitle()


@pytest.mark.parametrize("count", [3, 6, 7, 10, 12, 13, 14, 500])
def test_violation_intervals_hold_their_share_when_no_point_or_every_point_violates(count):
    """At a share of 0 or 1 the Wilson interval's end is the share; computed, it came out ~1e-17 past it for
    these counts, a negative error bar that matplotlib refused. Inside, the closed form to 1e-12: for 1 hit in
    `count`, (p + z²/2n ∓ z√(p(1−p)/n + z²/4n²)) / (1 + z²/n) with z = 1.959964."""
    from cablebot_cli.studies.figures import violation_probabilities

    statuses = np.array(["completed"] * (count - 1) + ["torque_limit"])
    probabilities = violation_probabilities([Column("status", "", "point", statuses)])
    for share, low, high in probabilities.values():
        assert low <= share <= high
    assert probabilities["status torque_limit"][1] > 0.0
    z, share = 1.959964, 1 / count
    half = z * np.sqrt(share * (1 - share) / count + z**2 / (4 * count**2))
    centre = share + z**2 / (2 * count)
    expected = ((centre - half) / (1 + z**2 / count), (centre + half) / (1 + z**2 / count))
    assert probabilities["status torque_limit"][1:] == pytest.approx(expected, rel=1e-6)
    assert _wilson(0, count)[0] == 0.0 and _wilson(count, count)[1] == 1.0

"""The one place that touches matplotlib: a new titled figure with its footer, and saving it to a file.

matplotlib is an optional dependency (the `plot` extra), so it is imported here, lazily, the first time a figure
is made: importing `cablebot_cli.plots` (or running `cablebot --help`) never loads it. Figures are built on
`matplotlib.figure.Figure` directly, without pyplot, so no GUI backend or global figure registry is involved;
saving picks the Agg, SVG or PDF renderer from the format.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from cablebot_cli.errors import missing_extra
from cablebot_cli.results import ResultFile

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.figure import Figure

FORMATS: tuple[str, ...] = ("png", "svg", "pdf")
"""File formats `save_figure` writes."""

DOTS_PER_INCH = 100
"""Raster resolution of PNG figures; vector formats ignore it."""

FOOTER_HEIGHT_IN = 0.28
"""Height kept free below the axes for the footer line, inches."""

LEGEND_ROW_HEIGHT_IN = 0.32
"""Height of a one-row figure legend above the footer, inches."""

# No timestamps, software versions or random ids in the files: the same result gives the same bytes.
_REPRODUCIBLE_METADATA: dict[str, dict[str, None]] = {
    "png": {"Software": None},
    "svg": {"Creator": None, "Date": None},
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
}
_SVG_ID_SALT = "cablebot"


def _figure_class() -> type[Figure]:
    """matplotlib's Figure class, or InputError saying how to install matplotlib when it is missing."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise missing_extra("plotting needs matplotlib", "plot") from None
    return Figure


def require_matplotlib() -> None:
    """Raise InputError now, before any work, when matplotlib is not installed."""
    _figure_class()


def footer_text(result: ResultFile) -> str:
    """`scenario icasbot_circle · icasbot_circle.h5 · simulation, status completed`: what a figure was made from."""
    attributes = result.attrs
    return (
        f"scenario {attributes.get('scenario_name', '?')} · {result.path.name} · "
        f"{result.kind}, status {attributes.get('status', '?')}"
    )


def _reserve_bottom(figure: Figure, height_in: float) -> None:
    """Keep the bottom `height_in` inches of `figure` free of axes (constrained layout ignores figure texts and
    legends placed by hand, so it is told to lay the axes out above them)."""
    bottom = height_in / figure.get_figheight()
    figure.get_layout_engine().set(rect=(0.0, bottom, 1.0, 1.0 - bottom))


def new_figure(result: ResultFile, title: str, *, size_in: tuple[float, float]) -> Figure:
    """An empty figure of `size_in` (width, height) inches with constrained layout, `title` on top and the
    footer (scenario name, file, kind and status) along the bottom edge."""
    figure = _figure_class()(figsize=size_in, dpi=DOTS_PER_INCH, layout="constrained")
    _reserve_bottom(figure, FOOTER_HEIGHT_IN)
    figure.suptitle(title)
    footer_middle = 0.5 * FOOTER_HEIGHT_IN / size_in[1]
    figure.text(0.01, footer_middle, footer_text(result), fontsize="small", color="0.35", va="center")
    return figure


def add_figure_legend(figure: Figure, handles: list[Artist]) -> None:
    """One legend for the whole figure, just above the footer (for panels that share their entries): in one row
    when it fits the figure's width, else in as few rows as fit (long labels, e.g. a study's points).

    matplotlib's "outside" legend locations overlap the title or the footer, so the rows are placed by hand."""
    columns = _legend_columns(figure, [str(handle.get_label()) for handle in handles])
    rows = -(-len(handles) // columns)
    _reserve_bottom(figure, FOOTER_HEIGHT_IN + rows * LEGEND_ROW_HEIGHT_IN)
    figure.legend(handles=handles, loc="lower center", ncols=columns, frameon=False,
                  bbox_to_anchor=(0.5, FOOTER_HEIGHT_IN / figure.get_figheight()))


def _legend_columns(figure: Figure, labels: list[str]) -> int:
    """The most columns (up to one per label) in which a legend of `labels` fits the figure's width. matplotlib
    fills a legend's columns one after another, each as wide as its widest entry: a handle, a pad and the label's
    text (measured in the legend's font), with a spacing between columns and a border around them."""
    from matplotlib import rcParams
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextToPath

    font = FontProperties(size=rcParams["legend.fontsize"])
    em_pt = font.get_size_in_points()
    measure = TextToPath()
    entry_pt = [(rcParams["legend.handlelength"] + rcParams["legend.handletextpad"]) * em_pt
                + measure.get_text_width_height_descent(label, font, ismath=False)[0] for label in labels]
    border_pt = 2.0 * (rcParams["legend.borderaxespad"] + rcParams["legend.borderpad"]) * em_pt
    available_pt = figure.get_figwidth() * 72.0
    for columns in range(len(labels), 1, -1):
        rows = -(-len(labels) // columns)
        widths = [max(entry_pt[start:start + rows]) for start in range(0, len(labels), rows)]
        spacing_pt = (len(widths) - 1) * rcParams["legend.columnspacing"] * em_pt
        if sum(widths) + spacing_pt + border_pt <= available_pt:
            return columns
    return 1


def save_figure(figure: Figure, target: Path, fmt: str) -> None:
    """Write `figure` to `target` in format `fmt` (one of FORMATS), reproducibly, through a temporary file and a
    rename, so that an interrupted save never leaves a truncated figure under the target name."""
    from matplotlib import rc_context

    temporary = target.with_name(f".{target.name}.tmp-{os.getpid()}")
    try:
        with rc_context({"svg.hashsalt": _SVG_ID_SALT}):
            figure.savefig(temporary, format=fmt, dpi=DOTS_PER_INCH, metadata=_REPRODUCIBLE_METADATA[fmt])
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise

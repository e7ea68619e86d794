"""Short `repr`s for the result containers: arrays shown by shape and dtype, not printed in full."""

from __future__ import annotations

import dataclasses

import numpy as np

_MAX_ITEMS_SHOWN = 6
"""Arrays and tuples up to this many items are shown in full; longer ones by their shape."""


def _short(value: object) -> str:
    if isinstance(value, np.ndarray):
        if value.size <= _MAX_ITEMS_SHOWN and value.ndim <= 1:
            return np.array2string(value, precision=6, separator=", ", max_line_width=1_000_000)
        return f"array(shape={value.shape}, dtype={value.dtype})"
    if isinstance(value, tuple) and len(value) > _MAX_ITEMS_SHOWN:
        return f"({len(value)} items)"
    if isinstance(value, float):
        return f"{value:.6g}"
    return repr(value)


def compact_repr(container: object) -> str:
    """`Run(payload_mass=4, monitors=Monitors(status='completed', ...), recording=Recording(time=array(...)...))`."""
    fields = ", ".join(
        f"{field.name}={_short(getattr(container, field.name))}" for field in dataclasses.fields(container)
    )
    return f"{type(container).__name__}({fields})"

"""Short `repr`s for the result containers: arrays shown by shape and dtype, not printed in full."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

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


def fields_repr(type_name: str, fields: Mapping[str, object]) -> str:
    """`Name(a=4, b=array(shape=(50, 6), dtype=float64))`: the given fields, each shown briefly."""
    return f"{type_name}({', '.join(f'{name}={_short(value)}' for name, value in fields.items())})"


def compact_repr(container: object) -> str:
    """`Run(payload_mass=4, monitors=Monitors(status='completed', ...), recording=Recording(time=array(...)...))`."""
    fields = {field.name: getattr(container, field.name) for field in dataclasses.fields(container)}
    return fields_repr(type(container).__name__, fields)

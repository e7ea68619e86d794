"""The two kinds of failure the CLI distinguishes.

`InputError` is the user's to fix (exit code 2): its message is one short paragraph that names the file,
the line or field path, and what was expected. Anything else that escapes is an internal failure (exit 1).
`missing_extra` is the InputError of a feature whose optional dependency is not installed, so that every such
message says how to install it in the same words.
"""


class InputError(Exception):
    """Invalid input: a usage mistake, an unreadable file, a schema violation, or a scenario the model
    cannot run (degenerate geometry, a start pose outside the workspace, gains with no real mapping)."""


def missing_extra(needs: str, extra: str) -> InputError:
    """The error for a feature whose optional dependency is not installed: `needs` says what needs what, and the
    message ends with how to install the `extra`, in a checkout (as the README does) or from a package index."""
    return InputError(
        f"{needs}, which is not installed; install the {extra} extra: pip install -e '.[{extra}]' in a checkout "
        f"(or pip install 'cablebot[{extra}]')"
    )

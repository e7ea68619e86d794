"""The two kinds of failure the CLI distinguishes.

`InputError` is the user's to fix (exit code 2): its message is one short paragraph that names the file,
the line or field path, and what was expected. Anything else that escapes is an internal failure (exit 1).
"""


class InputError(Exception):
    """Invalid input: a usage mistake, an unreadable file, a schema violation, or a scenario the model
    cannot run (degenerate geometry, a start pose outside the workspace, gains with no real mapping)."""

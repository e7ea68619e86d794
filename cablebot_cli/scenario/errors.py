"""The error every problem with a scenario's input raises."""

from cablebot_cli.errors import InputError


class ScenarioError(InputError):
    """A scenario file that cannot be read or does not satisfy the schema (exit code 2)."""

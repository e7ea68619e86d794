"""`python -m cablebot_cli` runs the same CLI as the `cablebot` console script.

The interrupt handlers are installed before the CLI's imports, so that a SIGINT or SIGTERM while they load
ends the command like any other interruption (exit 130/143, one line), not with a traceback.
"""

import sys

from cablebot_cli.interrupts import Interrupted, handling_interrupts

try:
    with handling_interrupts():
        from cablebot_cli.cli import main

        main()
except Interrupted as interruption:
    print(f"interrupted by {interruption.signal.name}; no output written", file=sys.stderr)
    sys.exit(interruption.exit_code)

"""`python -m cablebot_cli` runs the same CLI as the `cablebot` console script."""

from cablebot_cli.cli import main

main()

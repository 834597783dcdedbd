"""``python -m pandapen``: run the command-line interface."""

from pandapen_cli.main import main

main()

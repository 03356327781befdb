"""The `selfrep` command line: Typer for options, Hydra for every other knob."""

"""One module per subcommand: compose config → build the parts → run → write the run directory."""

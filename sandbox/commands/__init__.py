"""One module per `sandbox` subcommand: `add_arguments(parser)` and `run(args) -> int`."""

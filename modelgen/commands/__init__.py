"""The bodies of the `modelgen` commands, one module per kind of command (modelgen.cli parses and runs them)."""

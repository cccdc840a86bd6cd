"""The face gear's commands: tca, reproduce and calibrate, each a `modelgen.commands.Command`
registered as an entry point of the group `modelgen.commands` (in modelgen's pyproject.toml)."""

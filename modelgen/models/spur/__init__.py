"""A 1DOF spur-gear pair with backlash, nondimensional (model.toml): the validation model."""

"""Model files: a gear drive's coordinates, energies, mesh and parameters as TOML, read safely.

expressions  text -> sympy through a whitelist of the Python grammar (no eval, no sympify)
names        the names a model file may not declare (the derivation's, the generated C's, C's own)
wellposed    a ModelSpec's equations of motion exist: one check per rule (coordinates, mass
             matrix, potential, mesh coordinate, damping and forces)
loader       a model file -> ModelSpec, section by section
"""

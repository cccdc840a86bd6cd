"""What each section and key of a model file means and the rule it must meet: the docs' reference
table is built from this and from `modelgen.modelfile.loader.SECTIONS` / `ENTRY_KEYS`, and the build
fails if either names a key the other does not (so the table cannot go stale)."""

SECTION_DOCS = {
    "model": "The model's identity (required).",
    "coordinates": "One entry per generalised coordinate q (required; at least one).",
    "parameters": "One entry per constant the energies, mesh and forces may name.",
    "inputs": "Functions of time the generated code receives, each a Fourier series in the mesh phase.",
    "energy": "The energies of Lagrange's equations (required).",
    "mesh": "The mesh coordinate delta, its stiffness, damping and nonlinearity (required).",
    "forces": "The external forces, as their virtual work (required).",
    "damping": "Proportional damping (optional).",
    "time": "Nondimensional time (optional).",
    "drive": "What a run's speed and load are, and where the values come from (required).",
}

KEY_DOCS = {
    (
        "model",
        "name",
    ): "identifier of the model: `[a-z][a-z0-9_]*`, the generated files' folder and the C prefix; "
    "a shipped model's name is refused by `regenerate --model FILE` without `--out`",
    ("model", "title"): "one line naming the model (the generated header, the derivation's title)",
    ("model", "source"): "where the equations come from (paper, equation numbers)",
    ("energy", "kinetic"): "T, an expression in the coordinates, their velocities `dot(q)` and parameters; "
    "its mass matrix must be constant and positive definite",
    ("energy", "potential"): "V of the supports (quadratic in the coordinates)",
    ("mesh", "coordinate"): "delta = Gamma q, linear in the coordinates, no offset",
    ("mesh", "coordinate_name"): "the reduced state's name (default `delta`); refused if it clashes",
    ("mesh", "coordinate_description"): "what delta is, for the derivation and the Datasets",
    ("mesh", "coordinate_unit"): "delta's unit",
    ("mesh", "stiffness"): "k_m: a parameter or input expression (no coordinates)",
    ("mesh", "damping"): "c_m: an expression of parameters only",
    ("mesh", "nonlinearity"): "`backlash` (the dead zone f(delta) of half width `half_backlash`) or `none`",
    ("mesh", "half_backlash"): 'B, a parameter expression >= 0 (with `nonlinearity = "backlash"`)',
    (
        "forces",
        "virtual_work",
    ): "delta W of the external forces: no velocities; inputs and parameters allowed",
    ("damping", "rayleigh"): "[alpha, beta]: C = alpha M + beta K (parameter names or numbers)",
    ("time", "nondimensional_frequency"): "the frequency time is scaled by (a parameter expression)",
    ("drive", "speed"): "the name of a run's speed (the API's `speed`, the sweep's coordinate)",
    ("drive", "speed_unit"): "its unit",
    ("drive", "speed_description"): "what it is, for help texts and Datasets",
    ("drive", "frequency_per_speed"): "f_m = this x speed: the mesh (excitation) frequency per unit speed",
    ("drive", "load"): "the parameter that is a run's load (required)",
    ("drive", "load_unit"): "its unit",
    (
        "drive",
        "parameter_set",
    ): "a plugin of the entry-point group `modelgen.parameter_sets` that supplies values "
    "and inputs (e.g. `facegear`); without it the declared defaults are the values",
    ("drive", "cases"): "the parameter set's cases this model accepts (default: all of them)",
    ("coordinates", "description"): "what the coordinate is (required)",
    ("coordinates", "unit"): "its unit (required)",
    ("coordinates", "sign"): "one of the signs below (default `real`)",
    ("parameters", "description"): "what the parameter is (required)",
    ("parameters", "unit"): "its unit (required)",
    (
        "parameters",
        "sign",
    ): "one of the signs below (default `real`): checked on every value, and given to sympy",
    ("parameters", "default"): "its value when nothing else supplies one; must meet its sign and range",
    ("parameters", "range"): "[low, high], low <= high (inf allowed): every value must lie in it",
    ("inputs", "description"): "what the input is (required)",
    ("inputs", "unit"): "its unit (required)",
    ("inputs", "sign"): "as for parameters",
    ("inputs", "mean"): "the series' mean (a number or parameter names, never the load)",
    ("inputs", "cos"): "[a_1, a_2, ...]: the cos(r theta) amplitudes",
    ("inputs", "sin"): "[b_1, b_2, ...]: the sin(r theta) amplitudes",
}

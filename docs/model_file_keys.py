"""What each section and key of a model file means and the rule it must meet: the docs' reference
table is built from this and from `modelgen.modelfile.loader.SECTIONS` / `ENTRY_KEYS`, and the build
fails if either names a key the other does not (so the table cannot go stale)."""

SECTION_DOCS = {
    "model": "The model's identity (required).",
    "coordinates": "One entry per generalised coordinate q (required; at least one).",
    "parameters": "One entry per constant the energies, mesh and forces may name.",
    "inputs": "Functions of time the generated code receives, each a Fourier series in the mesh phase.",
    "energy": "The energies of Lagrange's equations (required); any further key `kinetic_NAME` or "
    "`potential_NAME` is one more term, added to `kinetic` or `potential` (a family's, one per member).",
    "mesh": "The mesh coordinate delta, its stiffness, damping and nonlinearity (one mesh: this or "
    "`[meshes]`).",
    "meshes": "Several meshes, one table `[meshes.NAME]` each (at most 64; not with `[mesh]`): "
    "`coordinate` (delta_NAME = Gamma_NAME q, linear, no offset), `stiffness` (one of the `[inputs]`), "
    "`damping` (of parameters), `nonlinearity` (`backlash` or `none`), `half_backlash` (a parameter, "
    "with backlash), `description`, `unit` (default `m`); NAME names the mesh in results and, where "
    "the reduction applies, the reduced state.",
    "forces": "The external forces, as their virtual work (required).",
    "damping": "Proportional damping (optional).",
    "time": "Nondimensional time (optional).",
    "drive": "What a run's speed and load are, and where the values come from (required).",
    "reference": "Published natural frequencies of the file's default values, which `modelgen modes` prints "
    "beside the model's, with each mode's relative error, while no value but the load differs from its "
    "default (optional; the planetary sets carry Lin & Parker's).",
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
    ("drive", "frequency_per_speed"): "f_m = this x speed: the mesh (excitation) frequency per unit speed; "
    "a number, an expression of numbers and `pi`, or (without a parameter_set) of parameters but the load",
    ("drive", "speed_range"): "[low, high], 0 < low < high: the operating range a sweep covers when no "
    "speeds are given (`--points N`)",
    (
        "reference",
        "label",
    ): "the table's name, heading its column (a non-empty text of at most 40 characters)",
    ("reference", "note"): "where the values come from (a text)",
    ("reference", "natural_frequencies_hz"): "the frequencies (Hz), ascending, one per mode (a repeated "
    "frequency once per mode; 0 for a rigid-body mode), at most one per coordinate",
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
    ("parameters", "default"): "its value when nothing else supplies one: a number or an expression of "
    'numbers and `pi` (`"2*pi*(3 - 1)/4"`); must meet its sign and range',
    ("parameters", "range"): "[low, high], low <= high (inf allowed): every value must lie in it",
    ("inputs", "description"): "what the input is (required)",
    ("inputs", "unit"): "its unit (required)",
    ("inputs", "sign"): "as for parameters",
    ("inputs", "mean"): "the series' mean: a number, a parameter or an expression of parameters (never "
    "the load), as is every term below",
    ("inputs", "cos"): "[a_1, a_2, ...]: the cos(r theta) amplitudes",
    ("inputs", "sin"): "[b_1, b_2, ...]: the sin(r theta) amplitudes",
    ("inputs", "wave"): '`"rectangular"`: the series of a mesh stiffness from its contact ratio (with '
    "contact_ratio, variation, harmonics; not with cos, sin)",
    ("inputs", "contact_ratio"): "epsilon >= 1: one more tooth pair in contact for the fraction "
    "epsilon - floor(epsilon) of each mesh period, from its start",
    ("inputs", "variation"): "the stiffness step between the two contact states (peak to peak)",
    ("inputs", "harmonics"): "the wave's harmonics kept, 1..200 (a run takes at least "
    "160 steps per mesh period per harmonic of a time-varying input)",
    ("inputs", "phase"): "gamma, in mesh periods (default 0): the series is taken at theta - 2 pi gamma "
    "(a mesh's lag, as planet mesh phasing)",
}

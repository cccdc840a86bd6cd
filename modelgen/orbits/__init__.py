"""Periodic orbits: the flow over mesh periods, shooting, Floquet multipliers and continuation.

flow          the state after whole mesh periods and its derivative, the monodromy matrix (the
              generated C, each step split at |delta| = B; or CVODES with forward sensitivities)
floquet       multipliers, their crossings of the unit circle, Mathieu and parametric charts
shooting      periodic orbits by Newton's method on the Poincaré map (`shoot`)
continuation  pseudo-arclength continuation in speed, located bifurcations, branch switching,
              `trace` (sweep up and down, then continue what the sweep found)

Each takes an operating point (`Model.at`) and a `RunPlan` (its method, steps per mesh period and
limits reach every flow): `flow_at`, `shoot_at`, `continue_orbit_at`; `flow`, `shoot` and
`continue_orbit` are their keyword forms. The modules import one way (continuation -> shooting ->
floquet, flow); this package's ``__init__`` imports none of them, so that ``modelgen.orbits.flow``
loads no sweep.
"""

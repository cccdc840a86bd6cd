"""DerivedModel -> the derivation page: Markdown with LaTeX, stage by stage, to hold against its source.

The steps are the same for every model; a model's parameter set (`modelgen.parameter_sets`) may
number them as its source does and add its own paragraphs (`DerivationNotes`, keys in STEPS). The
page is written section by section (SECTIONS, each a function of one `_Printer`); an equation wider
than the site's column is broken into aligned lines by the width estimate `latex_width`.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

import sympy as sp

from modelgen.derive import DerivedModel
from modelgen.parameter_sets import DerivationNotes
from modelgen.texts import markdown_text as md

# The keys a parameter set's DerivationNotes may number (equation_numbers) or follow with a paragraph
STEPS = (
    "energies",
    "coordinates",
    "kinetic",
    "potential",
    "mesh_coordinate",
    "lagrange",
    "gamma",
    "lagrange_equations",
    "split",
    "mass",
    "stiffness",
    "external_force",
    "mesh_force",
    "reduction",
    "reduced_coordinates",
    "reduced_mass",
    "psi",
    "reduced_stiffness",
    "reduced_mesh_force",
    "reduced_force",
    "damping_section",
    "damping",
    "state_section",
    "state_equation",
    "state",
    "A",
    "B",
    "linearisation",
)


# The site's column holds 38 em of display math (Furo at a 1280 px window: 726 px at MathJax's 19.1 px
# em). `latex_width` estimates a rendered width from the LaTeX; against the browser's measure of the
# face gears' derivations (tag included) it reads 0.78-1.2 times the true width, so equations are kept
# within 29.5 em (38 x 0.78). tests/docs/test_site.py measures the rendered widths themselves.
COLUMN_EM = 29.5
_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|\s+|.", re.S)
_ARGUMENT_ONLY = {"dot", "ddot", "mathbf", "bar", "mathrm", "operatorname", "boldsymbol", "hat", "tilde"}
_SPACES = {"quad": 1.0, "qquad": 2.0, ":": 0.22, ",": 0.17, ";": 0.28, "!": -0.17, " ": 0.25}
_FUNCTIONS = {"sin", "cos", "tan", "exp", "log", "ln", "sinh", "cosh", "tanh"}


def _group(tokens: list[str], i: int) -> tuple[list[str], int]:
    """The argument that starts at tokens[i] (a braced group or one token) and the index after it."""
    if i >= len(tokens):
        return [], i
    if tokens[i] != "{":
        return [tokens[i]], i + 1
    depth = 0
    for j in range(i, len(tokens)):
        depth += (tokens[j] == "{") - (tokens[j] == "}")
        if depth == 0:
            return tokens[i + 1 : j], j + 1
    return tokens[i + 1 :], len(tokens)


def _split(tokens: list[str], separator: str) -> list[list[str]]:
    """tokens split at `separator` outside braces and environments."""
    parts: list[list[str]] = [[]]
    depth = 0
    for t in tokens:
        depth += (t in ("{", "\\begin")) - (t in ("}", "\\end"))
        if t == separator and depth == 0:
            parts.append([])
        else:
            parts[-1].append(t)
    return parts


def _width(tokens: list[str]) -> float:
    """Estimated width in em of one row of LaTeX tokens."""
    w, i = 0.0, 0
    while i < len(tokens):
        t = tokens[i]
        i += 1
        if t in ("{", "}", "&", "\\\\"):
            continue
        if t == "\\begin":
            env, i = _group(tokens, i)
            depth, j = 1, i
            while j < len(tokens) and depth:
                depth += (tokens[j] == "\\begin") - (tokens[j] == "\\end")
                j += 1
            rows = [_split(r, "&") for r in _split(tokens[i : j - 1], "\\\\")]
            _, i = _group(tokens, j)
            columns = max(len(r) for r in rows)
            w += sum(max(_width(r[c]) for r in rows if c < len(r)) for c in range(columns))
            w += 1.0 * (columns - 1) + (1.0 if "".join(env) == "cases" else 0.0)
        elif t == "\\frac":
            numerator, i = _group(tokens, i)
            denominator, i = _group(tokens, i)
            w += max(_width(numerator), _width(denominator)) + 0.25
        elif t in ("^", "_"):
            script, i = _group(tokens, i)
            w += 0.7 * _width(script)
        elif t in ("\\left", "\\right"):
            w += 0.0 if tokens[i : i + 1] == ["."] else 0.4
            i += 1
        elif t in ("\\text", "\\tag"):
            text, i = _group(tokens, i)
            w += (0.6 if t == "\\tag" else 0.5) * len("".join(text)) + (3.0 if t == "\\tag" else 0.0)
        elif t.startswith("\\") and t[1:] in _ARGUMENT_ONLY:
            argument, i = _group(tokens, i)
            w += _width(argument)
        elif t.startswith("\\") and t[1:] in _SPACES:
            w += _SPACES[t[1:]]
        elif t.startswith("\\") and t[1:] in _FUNCTIONS:
            w += 0.5 * len(t[1:]) + 0.17
        elif t.startswith("\\") and len(t) > 1:
            w += 0.6
        else:
            w += 0.9 if t in "+-=<>" else 0.3 if t in "(),[]|" else 0.6
    return w


def latex_width(latex: str) -> float:
    """Estimated rendered width in em of a display equation (its widest row)."""
    tokens = [t for t in _TOKEN.findall(latex) if not t.isspace()]
    return max(_width(row) for row in _split(tokens, "\\\\"))


def _top_level_terms(latex: str) -> list[str]:
    """A sum's LaTeX cut before each top-level ` + ` / ` - ` (outside braces, \\left-\\right, environments)."""
    terms, depth, start, i = [], 0, 0, 0
    while i < len(latex):
        if latex.startswith(("\\left", "\\begin"), i) or latex[i] == "{":
            depth += 1
        elif latex.startswith(("\\right", "\\end"), i) or latex[i] == "}":
            depth -= 1
        elif depth == 0 and i > start and latex.startswith((" + ", " - "), i):
            terms.append(latex[start:i])
            start = i + 1
        i += 1
    return [*terms, latex[start:]]


def _rows(latex: str) -> str:
    """One source line per row of a matrix or case list (the source reads as it renders)."""
    return latex.replace("\\\\", "\\\\\n")


def _sum_lines(latex: str, after: str, room: float) -> list[str] | None:
    """A sum's LaTeX (and `after`) as lines of whole terms, each within `room` em; None if a term is wider."""
    lines = [""]
    for term in _top_level_terms(latex):
        trial = f"{lines[-1]} {term}".strip()
        if lines[-1] and latex_width(trial) > room - 1.0:  # continuation lines are indented by a quad
            lines.append(term)
        else:
            lines[-1] = trial
    lines[-1] += after
    return None if any(latex_width(line) > room - 1.0 for line in lines) else lines


def _column_blocks(matrix: sp.MatrixBase, tex, room: float, after: str = "") -> list[str] | None:
    """A matrix as blocks of its columns, each within `room` em: the bracket opens on the first block
    and closes on the last. None if one column alone is wider."""
    for count in range(1, matrix.cols + 1):  # the fewest blocks of even size that fit
        size = -(-matrix.cols // count)
        blocks = [list(range(c, min(c + size, matrix.cols))) for c in range(0, matrix.cols, size)]
        if all(latex_width(tex(matrix[:, b])) <= room - 1.0 for b in blocks):
            break
    else:
        return None
    lines = []
    for k, b in enumerate(blocks):
        inner = tex(matrix[:, b]).removeprefix("\\left[").removesuffix("\\right]")
        opening = "\\left[" if k == 0 else "\\left."
        closing = "\\right]" + after if k == len(blocks) - 1 else "\\right."
        lines.append(f"{opening}{inner}{closing}")
    return lines


def _dot_names(model: DerivedModel) -> dict[sp.Symbol, str]:
    """LaTeX for the velocity and acceleration symbols: x_p_dot -> \\dot{x}_{p}."""
    names = {}
    for s in (*model.full.coordinates, *model.reduced.coordinates):
        base = sp.latex(s)
        names[sp.Symbol(s.name + "_dot", real=True)] = f"\\dot{{{base}}}"
        names[sp.Symbol(s.name + "_ddot", real=True)] = f"\\ddot{{{base}}}"
    return names


def _free_names(model: DerivedModel) -> set[str]:
    """Every symbol and function name the model's expressions use (a printed name must not be one)."""
    exprs = [
        model.full.kinetic_energy,
        model.full.potential_energy,
        model.full.mesh_force,
        *model.full.external_force,
        *model.state.rhs,
    ]
    names = {s.name for e in exprs for s in e.free_symbols}
    names |= {str(f.func) for e in exprs for f in e.atoms(sp.Function)}
    return names | {p.symbol.name for p in (*model.parameters, *model.inputs)}


def _linear_mesh_force(model: DerivedModel, delta: sp.Symbol) -> sp.Expr:
    """k_m delta + c_m delta_dot: the mesh force at f(delta) = delta."""
    force = model.full.mesh_force
    return force.xreplace({model.spec.nonlinearity(delta): delta}) if model.spec.nonlinearity else force


def _collected_lagrange(model: DerivedModel, delta: sp.Symbol, delta_dot: sp.Symbol) -> list[sp.Expr]:
    """Each Lagrange equation as M q'' + K q + Gamma_i (c_m delta_dot + k_m delta) - Q_i, the mesh
    coordinate kept by name; checked to expand to the derived equation exactly (else the expanded one)."""
    full = model.full
    linear = _linear_mesh_force(model, delta)
    acc = sp.Matrix([sp.Symbol(c.name + "_ddot", real=True) for c in full.coordinates])
    q, qd = sp.Matrix(full.coordinates), sp.Matrix(full.velocities)
    back = {delta: full.mesh_coordinate, delta_dot: (full.gamma * qd)[0]}
    equations = []
    for i, derived in enumerate(full.lagrange_equations):
        collected = (full.mass[i, :] * acc)[0] + (full.stiffness[i, :] * q)[0]
        collected += full.gamma[i] * linear - full.external_force[i]
        exact = sp.expand(collected.xreplace(back) - derived) == 0
        equations.append(collected if exact else derived)
    return equations


@dataclass(frozen=True)
class _Printer:
    """What every section prints with: the model, its notes, and the names of its repeated
    subexpressions (the backlash function as f(delta), the mesh force as P, Gamma M^-1 Gamma^T as
    1/m_e), each only where no name of the model's own is the same."""

    model: DerivedModel
    notes: DerivationNotes
    names: dict  # symbol -> its LaTeX (velocities, accelerations, f(delta))
    named: dict  # the backlash function's expressions -> f_delta
    renamed: dict  # "mesh": the mesh force -> P, "mass": Gamma M^-1 Gamma^T -> 1/m_e (empty if unnamed)
    delta: sp.Symbol  # the argument of f in the printed backlash function
    delta_dot: sp.Symbol
    f_delta: sp.Symbol
    P: sp.Symbol | None
    m_e: sp.Symbol | None
    inverse_mass: sp.Expr

    @classmethod
    def of(cls, model: DerivedModel, notes: DerivationNotes) -> _Printer:
        spec, full, red, st = model.spec, model.full, model.reduced, model.state
        delta = sp.Symbol("delta", real=True)
        delta_dot = sp.Symbol("delta_dot", real=True)
        names = _dot_names(model)
        names.setdefault(delta_dot, "\\dot{\\delta}")
        taken = _free_names(model)
        f_delta = sp.Symbol("f_of_delta")  # printed f(\\delta), sorted as an f
        names[f_delta] = "f(\\delta)" if "f" not in taken else "f_{b}(\\delta)"
        named: dict = {}
        if spec.nonlinearity is not None:
            named[spec.nonlinearity(delta)] = f_delta
            named[spec.nonlinearity(red.mesh_coordinate)] = f_delta
        P = sp.Symbol("P") if "P" not in taken else None
        inverse_mass = red.mesh_column[-1] if red.reduced else sp.S.One
        m_e = sp.Symbol("m_e", positive=True) if "m_e" not in taken and not inverse_mass.is_number else None
        renamed = {
            "mesh": {} if P is None else {st.mesh_force: P, full.mesh_force: P},
            "mass": {} if m_e is None else {inverse_mass: 1 / m_e},
        }
        return cls(model, notes, names, named, renamed, delta, delta_dot, f_delta, P, m_e, inverse_mass)

    @property
    def numbers(self) -> Mapping[str, str]:
        return self.notes.equation_numbers

    def cite(self, step: str) -> str:
        """ " (eqs 1-4)" in headings and prose, where the source numbers the step."""
        return f" ({self.numbers[step]})" if step in self.numbers else ""

    def note(self, step: str) -> list[str]:
        """The parameter set's paragraph after `step`, if it has one."""
        return [self.notes.paragraphs[step] + "\n"] if step in self.notes.paragraphs else []

    def latex(self, expr) -> str:
        return sp.latex(
            expr, mat_delim="[", mat_str="matrix", symbol_names=self.names, fold_func_brackets=True
        )

    def tex(self, expr, *, mesh: bool = False, mass: bool = False) -> str:
        """LaTeX of expr, f(delta) by name; with `mesh` the mesh force as P, with `mass` 1/m_e."""
        for key, on in (("mesh", mesh), ("mass", mass)):
            if on and self.renamed[key]:
                expr = expr.xreplace(self.renamed[key])
        return self.latex(expr.xreplace(self.named))

    def pieces(self, expr, body: str, after: str, room: float, **kw) -> list[str] | None:
        """body (expr's LaTeX) + after as lines each within `room` em, or None if it cannot be."""
        if latex_width(body + after) <= room:
            return [body + after]
        if isinstance(expr, sp.MatrixBase):
            return _column_blocks(expr, lambda m: self.tex(m, **kw), room, after)
        if isinstance(expr, sp.Add):
            return _sum_lines(body, after, room)
        return None

    def display(
        self, lhs: str, expr, step: str | None = None, after: str = "", relation: str = "=", **kw
    ) -> str:
        """`lhs = expr` as a display equation within the column: one line, or aligned lines."""
        tag = f" \\tag{{{self.numbers[step]}}}" if step in self.numbers else ""
        body = self.tex(expr, **kw)
        line = f"{lhs} {relation} {body}{after}"
        if latex_width(line + tag) <= COLUMN_EM:
            return f"$$\n{_rows(line)}{tag}\n$$\n"
        head, _, chain = lhs.partition(" = ") if relation == "=" else (lhs, "", "")
        room = COLUMN_EM - latex_width(f"{head} {relation}") - latex_width(tag) - 1.0
        lines = self.pieces(expr, body, after, room, **kw) or [body + after]
        rows = (
            [f"{head} &{relation} {chain}", f"&{relation} {lines[0]}"]
            if chain
            else [f"{head} &{relation} {lines[0]}"]
        )
        rows += [f"&\\quad {line}" for line in lines[1:]]
        aligned = " \\\\\n".join(_rows(r) for r in rows)
        return f"$$\n\\begin{{aligned}}\n{aligned}\n\\end{{aligned}}{tag}\n$$\n"


def _introduction(p: _Printer) -> list[str]:
    """The title, the model's source, the notation and the inputs; the table of parameters."""
    model, spec = p.model, p.model.spec
    return [
        f"# Derivation: {md(spec.title)}\n",
        f"Model `{spec.name}`, after {md(spec.source)}. Generated by `modelgen regenerate` "
        f"(sympy {sp.__version__}); every line below is printed from the expressions the C and "
        "CasADi code are generated from."
        + (" Equation numbers in brackets are the source's." if p.numbers else "")
        + "\n",
        "A dot denotes d/dt (`x_p_dot` is $\\dot x_p$). The inputs are functions of time whose values the "
        "generated code receives: "
        + ", ".join(f"${p.tex(qq.symbol)}$ ({md(qq.description)}, {md(qq.unit)})" for qq in model.inputs)
        + ".\n",
        "## Parameters\n",
        "| symbol | meaning | unit |\n|---|---|---|\n"
        + "".join(
            f"| ${p.tex(par.symbol)}$ | {md(par.description)} | {md(par.unit)} |\n"
            for par in model.parameters
        ),
    ]


def _coordinates_and_energies(p: _Printer) -> list[str]:
    """Section 1: the coordinates, T, V (the mesh's part in delta) and the mesh coordinate."""
    spec, full, delta = p.model.spec, p.model.full, p.delta
    k_mesh = sp.diff(_linear_mesh_force(p.model, delta), delta)
    supports = sp.expand(full.potential_energy - k_mesh * full.mesh_coordinate**2 / 2)
    return [
        f"\n## 1. Coordinates and energies{p.cite('energies')}\n",
        p.display("\\mathbf{q}", sp.Matrix(full.coordinates), "coordinates"),
        p.display("T", full.kinetic_energy, "kinetic"),
        p.display("V", supports + k_mesh * delta**2 / 2, "potential"),
        f"with the mesh coordinate, the {md(spec.mesh_coordinate_description)},\n",
        p.display("\\delta", full.mesh_coordinate, "mesh_coordinate"),
    ]


def _lagrange_equations(p: _Printer) -> list[str]:
    """Section 2: Gamma, each Lagrange equation collected, and its split into M, K, F_ex and NF1."""
    spec, full = p.model.spec, p.model.full
    damping = p.tex(spec.mesh_damping) if spec.mesh_damping.is_Symbol else f"({p.tex(spec.mesh_damping)})"
    out = [
        f"\n## 2. Lagrange's equations{p.cite('lagrange')}\n",
        p.display("\\Gamma = \\frac{\\partial \\delta}{\\partial \\mathbf{q}}", full.gamma, "gamma"),
        "Lagrange's equations"
        + p.cite("lagrange_equations")
        + ", with the mesh dissipation $D = \\tfrac12 "
        + damping
        + " (\\Gamma \\dot{\\mathbf q})^2$ "
        "and the generalised forces of the external loads' virtual work, read (left side minus $Q_i$, linear "
        "mesh; collected in $\\delta$ and $\\dot\\delta = \\Gamma\\dot{\\mathbf q}$, which the derivation "
        "checks expand to the equations it derived):\n",
    ]
    for c, e in zip(spec.coordinates, _collected_lagrange(p.model, p.delta, p.delta_dot)):
        out.append(p.display(f"{p.tex(sp.Symbol(c.name))}:\\quad", e, after=" = 0", relation=""))
    out += [
        "They split exactly (the derivation checks the residual is zero) into "
        "$\\mathbf M \\ddot{\\mathbf q} + \\mathbf K \\mathbf q + \\mathbf{NF1} = \\mathbf F_{ex}$"
        f"{p.cite('split')} with\n",
        p.display("\\mathbf M", full.mass, "mass"),
        p.display("\\mathbf K", full.stiffness, "stiffness"),
        p.display("\\mathbf F_{ex}", full.external_force, "external_force"),
        *p.note("external_force"),
    ]
    return out + _mesh_force(p)


def _mesh_force(p: _Printer) -> list[str]:
    """Section 2's end: the mesh force P and the backlash function f(delta) it is written with."""
    spec, full, numbers = p.model.spec, p.model.full, p.numbers
    tag = f" \\tag{{{numbers['mesh_force']}}}" if "mesh_force" in numbers else ""
    force = f"P = {p.tex(full.mesh_force)}" if p.P is not None else p.tex(full.mesh_force)
    nf1 = f"\\Gamma^T P,\\quad {force}" if p.P is not None else f"\\Gamma^T \\left({force}\\right)"
    definition = p.latex(spec.nonlinearity(p.delta) if spec.nonlinearity else p.delta)
    return [
        f"The mesh force{' $P$' if p.P is not None else ''} replaces $\\delta$ by the "
        f"{'backlash ' if spec.nonlinearity else ''}function "
        f"${p.tex(p.f_delta)}$"
        + (f" (eqs {numbers['mesh_force'].replace(', ', '-')})" if "mesh_force" in numbers else "")
        + ":\n",
        "$$\n\\begin{aligned}\n"
        f"\\mathbf{{NF1}} &= {nf1} \\\\\n{p.tex(p.f_delta)} &= {_rows(definition)}\n"
        f"\\end{{aligned}}{tag}\n$$\n",
        "Here $\\dot\\delta$ is $\\Gamma\\dot{\\mathbf q}$, the relative velocity of the contact along the line "
        "of action."
        + (" " + p.notes.paragraphs["mesh_force"] if "mesh_force" in p.notes.paragraphs else "")
        + "\n",
    ]


def _reduction(p: _Printer) -> list[str]:
    """Section 3: the reduced coordinates, {M}, Psi, {K}, NF (with 1/m_e) and F, or why not reduced."""
    full, red = p.model.full, p.model.reduced
    x = sp.Matrix(red.coordinates)
    out = [f"\n## 3. Reduction to the relative coordinate{p.cite('reduction')}\n", red.reason + "\n\n"]
    if not red.reduced:
        return out + [p.display("\\mathbf x", x)]
    out += [
        p.display("\\mathbf x", x, "reduced_coordinates"),
        p.display("\\{\\mathbf M\\}", red.mass, "reduced_mass"),
        p.display("\\Psi = \\Gamma \\mathbf M^{-1} \\mathbf K \\mathbf q", red.psi, "psi"),
        p.display("\\{\\mathbf K\\}", red.stiffness, "reduced_stiffness"),
        p.display("\\mathbf{NF}", red.mesh_column * sp.Symbol("P"), "reduced_mesh_force", mass=True),
    ]
    if p.m_e is not None:
        out += [
            "with $P$ the mesh force and $m_e$ the mesh's effective mass, the last entry of the column "
            "being\n",
            p.display("\\frac{1}{m_{e}} = \\Gamma\\mathbf M^{-1}\\Gamma^T", p.inverse_mass),
        ]
    else:
        out.append(
            f"with $P = {p.tex(full.mesh_force)}$ the mesh force; the last entry of the column is "
            "$\\Gamma\\mathbf M^{-1}\\Gamma^T$.\n"
        )
    return out + [p.display("\\mathbf F", red.force, "reduced_force")]


def _damping(p: _Printer) -> list[str]:
    """Section 4: the proportional damping C of the reduced system."""
    damping = p.model.reduced.damping
    of = f" of eq {p.numbers['reduced_stiffness']}" if "reduced_stiffness" in p.numbers else " above"
    return [
        f"\n## 4. Proportional damping{p.cite('damping_section')}\n",
        p.display("\\mathbf C = \\alpha\\{\\mathbf M\\} + \\beta\\{\\mathbf K\\}", damping, "damping"),
        f"With the non-symmetric $\\{{\\mathbf K\\}}${of} this is exactly the Rayleigh damping "
        "$\\alpha\\mathbf M + \\beta\\mathbf K$ of the unreduced system, carried through the reduction: "
        "its $\\delta$ row is $\\Gamma\\mathbf M^{-1}(\\alpha\\mathbf M + \\beta\\mathbf K)\\dot{\\mathbf q}$.\n",
    ]


def _state_equation(p: _Printer) -> list[str]:
    """Section 5: the state, {A} and {B} in nondimensional time, and the rhs the code integrates."""
    st = p.model.state
    out = [
        f"\n## 5. State equation{p.cite('state_section')}\n",
        p.display("\\mathbf X = (\\mathbf x, \\dot{\\mathbf x})", sp.Matrix(st.state), "state"),
        "In nondimensional time $\\tau = \\varpi t$ (primes are $d/d\\tau$), "
        f"$\\mathbf X' = \\{{\\mathbf A\\}}\\mathbf X + \\{{\\mathbf B\\}}(\\mathbf F - "
        f"\\mathbf{{NF}})${p.cite('state_equation')} with\n",
        *_state_matrices(p),
        "where $\\mathbf X = (\\mathbf x, \\mathbf x')$ and $\\mathbf{NF}$ takes $\\dot\\delta = \\varpi\\delta'$."
        + (" " + p.notes.paragraphs["state"] if "state" in p.notes.paragraphs else "")
        + "\n\n",
        "The generated code integrates the same equation in physical time, $\\dot{\\mathbf X} = \\mathbf "
        "g(\\mathbf X, \\mathbf u, \\mathbf p)$"
        + (", with $P$ the mesh force" if p.P is not None else "")
        + (" and $m_e$ the effective mass" if p.m_e is not None else "")
        + ":\n",
    ]
    for s, e in zip(st.state, st.rhs):
        out.append(p.display(f"\\frac{{d}}{{dt}}{p.tex(s)}", e, mesh=True, mass=True))
    return out


def _state_matrices(p: _Printer) -> list[str]:
    """{A} and {B} whole, or (too wide as a whole) by their n x n blocks."""
    numbers = p.numbers
    n = len(p.model.reduced.coordinates)
    A, B = p.model.state.A_tau, p.model.state.B_tau
    blocks = A[:n, :n].is_zero_matrix and A[:n, n:] == sp.eye(n) and B[:n, :].is_zero_matrix
    if not (blocks and latex_width(p.tex(A)) > COLUMN_EM):
        return [p.display("\\{\\mathbf A\\}", A, "A"), p.display("\\{\\mathbf B\\}", B, "B")]
    return [
        "$$\n\\{\\mathbf A\\} = \\left[\\begin{matrix}\\mathbf 0 & \\mathbf I\\\\\n"
        "\\mathbf A_{21} & \\mathbf A_{22}\\end{matrix}\\right],\\quad "
        "\\{\\mathbf B\\} = \\left[\\begin{matrix}\\mathbf 0\\\\\n\\mathbf B_{2}\\end{matrix}\\right]"
        + (f" \\tag{{{numbers['A']}}}" if "A" in numbers else "")
        + "\n$$\n",
        f"with $\\mathbf 0$ and $\\mathbf I$ the {n} × {n} zero and identity matrices and\n",
        p.display("\\mathbf A_{21} = -\\{\\mathbf M\\}^{-1}\\{\\mathbf K\\}/\\varpi^2", A[n:, :n]),
        p.display("\\mathbf A_{22} = -\\{\\mathbf M\\}^{-1}\\mathbf C/\\varpi", A[n:, n:]),
        p.display(
            "\\mathbf B_{2} = \\{\\mathbf M\\}^{-1}/\\varpi^2",
            B[n:, :],
            "B" if numbers.get("B") != numbers.get("A") else None,
        ),
    ]


def _linearisation(p: _Printer) -> list[str]:
    """Section 6: the linear stiffness K_lin of the natural frequencies."""
    return [
        "\n## 6. Linearisation for the natural frequencies\n",
        f"At ${p.tex(p.f_delta)} = \\delta$ and the inputs' means, the undamped system "
        "$\\{\\mathbf M\\}\\ddot{\\mathbf x} + \\mathbf K_{lin}\\mathbf x = 0$ gives the natural frequencies:\n",
        p.display("\\mathbf K_{lin}", p.model.reduced.linear_stiffness, mass=True),
        "Its eigenvalues equal the non-zero eigenvalues of the unreduced "
        "$\\mathbf M\\ddot{\\mathbf q} + (\\mathbf K + k\\,\\Gamma^T\\Gamma)\\mathbf q = 0$ with $k$ the mean mesh "
        "stiffness (checked by the tests on random parameter sets)."
        + (" " + p.notes.paragraphs["linearisation"] if "linearisation" in p.notes.paragraphs else "")
        + "\n",
    ]


# the page's sections in order, each DerivedModel (through its _Printer) -> Markdown parts
SECTIONS = (
    _introduction,
    _coordinates_and_energies,
    _lagrange_equations,
    _reduction,
    _damping,
    _state_equation,
    _linearisation,
)


def derivation_markdown(model: DerivedModel, notes: DerivationNotes = DerivationNotes()) -> str:
    """The whole derivation document of one model, numbered and annotated by `notes`.

    Repeated subexpressions are printed by name once defined (the backlash function as f(delta), the
    mesh force as P, Gamma M^-1 Gamma^T as 1/m_e), and an equation wider than the site's column is
    broken into aligned lines: a sum between whole terms, a matrix by blocks of columns."""
    unknown = sorted((set(notes.equation_numbers) | set(notes.paragraphs)) - set(STEPS))
    if unknown:
        raise ValueError(f"derivation notes name unknown steps {unknown}: known are {', '.join(STEPS)}")
    printer = _Printer.of(model, notes)
    out = [part for section in SECTIONS for part in section(printer)]
    return "\n".join(part.rstrip("\n") + "\n" for part in out)

"""DerivedModel -> the derivation as Markdown with LaTeX, stage by stage, to hold against its source.

The steps are the same for every model; a model's parameter set (`modelgen.parameter_sets`) may
number them as its source does and add its own paragraphs (`DerivationNotes`, keys in STEPS).
"""

from __future__ import annotations

import re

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


def derivation_markdown(model: DerivedModel, notes: DerivationNotes = DerivationNotes()) -> str:
    """The whole derivation document of one model, numbered and annotated by `notes`.

    Repeated subexpressions are printed by name once defined (the backlash function as f(delta), the
    mesh force as P, Gamma M^-1 Gamma^T as 1/m_e), and an equation wider than the site's column is
    broken into aligned lines: a sum between whole terms, a matrix by blocks of columns."""
    unknown = sorted((set(notes.equation_numbers) | set(notes.paragraphs)) - set(STEPS))
    if unknown:
        raise ValueError(f"derivation notes name unknown steps {unknown}: known are {', '.join(STEPS)}")
    spec, full, red, st = model.spec, model.full, model.reduced, model.state
    numbers = notes.equation_numbers

    def cite(step: str) -> str:  # " (eqs 1-4)" in headings and prose, where the source numbers it
        return f" ({numbers[step]})" if step in numbers else ""

    q = sp.Matrix(full.coordinates)
    x = sp.Matrix(red.coordinates)
    delta = sp.Symbol("delta", real=True)  # the argument of f in the printed backlash function
    delta_dot = sp.Symbol("delta_dot", real=True)
    names = _dot_names(model)
    names.setdefault(delta_dot, "\\dot{\\delta}")
    taken = _free_names(model)

    # the names of repeated subexpressions, each only where no name of the model's own is the same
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

    def tex(expr, *, mesh: bool = False, mass: bool = False) -> str:
        """LaTeX of expr, f(delta) by name; with `mesh` the mesh force as P, with `mass` 1/m_e."""
        for key, on in (("mesh", mesh), ("mass", mass)):
            if on and renamed[key]:
                expr = expr.xreplace(renamed[key])
        return latex(expr.xreplace(named))

    def latex(expr) -> str:
        return sp.latex(expr, mat_delim="[", mat_str="matrix", symbol_names=names, fold_func_brackets=True)

    def pieces(expr, body: str, after: str, room: float, **kw) -> list[str] | None:
        """body (expr's LaTeX) + after as lines each within `room` em, or None if it cannot be."""
        if latex_width(body + after) <= room:
            return [body + after]
        if isinstance(expr, sp.MatrixBase):
            return _column_blocks(expr, lambda m: tex(m, **kw), room, after)
        if isinstance(expr, sp.Add):
            return _sum_lines(body, after, room)
        return None

    def display(lhs: str, expr, step: str | None = None, after: str = "", relation: str = "=", **kw) -> str:
        """`lhs = expr` as a display equation within the column: one line, or aligned lines."""
        tag = f" \\tag{{{numbers[step]}}}" if step in numbers else ""
        body = tex(expr, **kw)
        line = f"{lhs} {relation} {body}{after}"
        if latex_width(line + tag) <= COLUMN_EM:
            return f"$$\n{_rows(line)}{tag}\n$$\n"
        head, _, chain = lhs.partition(" = ") if relation == "=" else (lhs, "", "")
        room = COLUMN_EM - latex_width(f"{head} {relation}") - latex_width(tag) - 1.0
        lines = pieces(expr, body, after, room, **kw) or [body + after]
        rows = (
            [f"{head} &{relation} {chain}", f"&{relation} {lines[0]}"]
            if chain
            else [f"{head} &{relation} {lines[0]}"]
        )
        rows += [f"&\\quad {line}" for line in lines[1:]]
        aligned = " \\\\\n".join(_rows(r) for r in rows)
        return f"$$\n\\begin{{aligned}}\n{aligned}\n\\end{{aligned}}{tag}\n$$\n"

    out: list[str] = []
    add = out.append

    def note(step: str) -> None:
        if step in notes.paragraphs:
            add(notes.paragraphs[step] + "\n")

    add(f"# Derivation: {md(spec.title)}\n")
    add(
        f"Model `{spec.name}`, after {md(spec.source)}. Generated by `modelgen regenerate` "
        f"(sympy {sp.__version__}); every line below is printed from the expressions the C and "
        "CasADi code are generated from."
        + (" Equation numbers in brackets are the source's." if numbers else "")
        + "\n"
    )
    add(
        "A dot denotes d/dt (`x_p_dot` is $\\dot x_p$). The inputs are functions of time whose values the "
        "generated code receives: "
        + ", ".join(f"${tex(qq.symbol)}$ ({md(qq.description)}, {md(qq.unit)})" for qq in model.inputs)
        + ".\n"
    )

    add("## Parameters\n")
    add(
        "| symbol | meaning | unit |\n|---|---|---|\n"
        + "".join(f"| ${tex(p.symbol)}$ | {md(p.description)} | {md(p.unit)} |\n" for p in model.parameters)
    )

    linear = _linear_mesh_force(model, delta)
    k_mesh = sp.diff(linear, delta)
    supports = sp.expand(full.potential_energy - k_mesh * full.mesh_coordinate**2 / 2)
    add(f"\n## 1. Coordinates and energies{cite('energies')}\n")
    add(display("\\mathbf{q}", q, "coordinates"))
    add(display("T", full.kinetic_energy, "kinetic"))
    add(display("V", supports + k_mesh * delta**2 / 2, "potential"))
    add(f"with the mesh coordinate, the {md(spec.mesh_coordinate_description)},\n")
    add(display("\\delta", full.mesh_coordinate, "mesh_coordinate"))
    add(f"\n## 2. Lagrange's equations{cite('lagrange')}\n")
    add(display("\\Gamma = \\frac{\\partial \\delta}{\\partial \\mathbf{q}}", full.gamma, "gamma"))
    add(
        "Lagrange's equations"
        + cite("lagrange_equations")
        + ", with the mesh dissipation $D = \\tfrac12 "
        + (tex(spec.mesh_damping) if spec.mesh_damping.is_Symbol else f"({tex(spec.mesh_damping)})")
        + " (\\Gamma \\dot{\\mathbf q})^2$ "
        "and the generalised forces of the external loads' virtual work, read (left side minus $Q_i$, linear "
        "mesh; collected in $\\delta$ and $\\dot\\delta = \\Gamma\\dot{\\mathbf q}$, which the derivation "
        "checks expand to the equations it derived):\n"
    )
    for c, e in zip(spec.coordinates, _collected_lagrange(model, delta, delta_dot)):
        add(display(f"{tex(sp.Symbol(c.name))}:\\quad", e, after=" = 0", relation=""))
    add(
        "They split exactly (the derivation checks the residual is zero) into "
        f"$\\mathbf M \\ddot{{\\mathbf q}} + \\mathbf K \\mathbf q + \\mathbf{{NF1}} = \\mathbf F_{{ex}}${cite('split')} with\n"
    )
    add(display("\\mathbf M", full.mass, "mass"))
    add(display("\\mathbf K", full.stiffness, "stiffness"))
    add(display("\\mathbf F_{ex}", full.external_force, "external_force"))
    note("external_force")
    add(
        f"The mesh force{' $P$' if P is not None else ''} replaces $\\delta$ by the "
        f"{'backlash ' if spec.nonlinearity else ''}function "
        f"${tex(f_delta)}$"
        + (f" (eqs {numbers['mesh_force'].replace(', ', '-')})" if "mesh_force" in numbers else "")
        + ":\n"
    )
    tag = f" \\tag{{{numbers['mesh_force']}}}" if "mesh_force" in numbers else ""
    force = f"P = {tex(full.mesh_force)}" if P is not None else tex(full.mesh_force)
    nf1 = f"\\Gamma^T P,\\quad {force}" if P is not None else f"\\Gamma^T \\left({force}\\right)"
    definition = latex(spec.nonlinearity(delta) if spec.nonlinearity else delta)
    add(
        "$$\n\\begin{aligned}\n"
        f"\\mathbf{{NF1}} &= {nf1} \\\\\n{tex(f_delta)} &= {_rows(definition)}\n"
        f"\\end{{aligned}}{tag}\n$$\n"
    )
    add(
        "Here $\\dot\\delta$ is $\\Gamma\\dot{\\mathbf q}$, the relative velocity of the contact along the line "
        "of action."
        + (" " + notes.paragraphs["mesh_force"] if "mesh_force" in notes.paragraphs else "")
        + "\n"
    )

    add(f"\n## 3. Reduction to the relative coordinate{cite('reduction')}\n")
    add(red.reason + "\n\n")
    if red.reduced:
        add(display("\\mathbf x", x, "reduced_coordinates"))
        add(display("\\{\\mathbf M\\}", red.mass, "reduced_mass"))
        add(display("\\Psi = \\Gamma \\mathbf M^{-1} \\mathbf K \\mathbf q", red.psi, "psi"))
        add(display("\\{\\mathbf K\\}", red.stiffness, "reduced_stiffness"))
        add(display("\\mathbf{NF}", red.mesh_column * sp.Symbol("P"), "reduced_mesh_force", mass=True))
        if m_e is not None:
            add(
                "with $P$ the mesh force and $m_e$ the mesh's effective mass, the last entry of the column "
                "being\n"
            )
            add(display("\\frac{1}{m_{e}} = \\Gamma\\mathbf M^{-1}\\Gamma^T", inverse_mass))
        else:
            add(
                f"with $P = {tex(full.mesh_force)}$ the mesh force; the last entry of the column is "
                "$\\Gamma\\mathbf M^{-1}\\Gamma^T$.\n"
            )
        add(display("\\mathbf F", red.force, "reduced_force"))
    else:
        add(display("\\mathbf x", x))
    add(f"\n## 4. Proportional damping{cite('damping_section')}\n")
    add(display("\\mathbf C = \\alpha\\{\\mathbf M\\} + \\beta\\{\\mathbf K\\}", red.damping, "damping"))
    of = f" of eq {numbers['reduced_stiffness']}" if "reduced_stiffness" in numbers else " above"
    add(
        f"With the non-symmetric $\\{{\\mathbf K\\}}${of} this is exactly the Rayleigh damping "
        "$\\alpha\\mathbf M + \\beta\\mathbf K$ of the unreduced system, carried through the reduction: "
        "its $\\delta$ row is $\\Gamma\\mathbf M^{-1}(\\alpha\\mathbf M + \\beta\\mathbf K)\\dot{\\mathbf q}$.\n"
    )

    add(f"\n## 5. State equation{cite('state_section')}\n")
    X = sp.Matrix(st.state)
    add(display("\\mathbf X = (\\mathbf x, \\dot{\\mathbf x})", X, "state"))
    add(
        "In nondimensional time $\\tau = \\varpi t$ (primes are $d/d\\tau$), "
        f"$\\mathbf X' = \\{{\\mathbf A\\}}\\mathbf X + \\{{\\mathbf B\\}}(\\mathbf F - "
        f"\\mathbf{{NF}})${cite('state_equation')} with\n"
    )
    n = len(red.coordinates)
    A, B = st.A_tau, st.B_tau
    blocks = A[:n, :n].is_zero_matrix and A[:n, n:] == sp.eye(n) and B[:n, :].is_zero_matrix
    if blocks and latex_width(tex(A)) > COLUMN_EM:  # too wide as a whole: by its n x n blocks
        add(
            "$$\n\\{\\mathbf A\\} = \\left[\\begin{matrix}\\mathbf 0 & \\mathbf I\\\\\n"
            "\\mathbf A_{21} & \\mathbf A_{22}\\end{matrix}\\right],\\quad "
            "\\{\\mathbf B\\} = \\left[\\begin{matrix}\\mathbf 0\\\\\n\\mathbf B_{2}\\end{matrix}\\right]"
            + (f" \\tag{{{numbers['A']}}}" if "A" in numbers else "")
            + "\n$$\n"
        )
        add(f"with $\\mathbf 0$ and $\\mathbf I$ the {n} × {n} zero and identity matrices and\n")
        add(display("\\mathbf A_{21} = -\\{\\mathbf M\\}^{-1}\\{\\mathbf K\\}/\\varpi^2", A[n:, :n]))
        add(display("\\mathbf A_{22} = -\\{\\mathbf M\\}^{-1}\\mathbf C/\\varpi", A[n:, n:]))
        add(
            display(
                "\\mathbf B_{2} = \\{\\mathbf M\\}^{-1}/\\varpi^2",
                B[n:, :],
                "B" if numbers.get("B") != numbers.get("A") else None,
            )
        )
    else:
        add(display("\\{\\mathbf A\\}", A, "A"))
        add(display("\\{\\mathbf B\\}", B, "B"))
    add(
        "where $\\mathbf X = (\\mathbf x, \\mathbf x')$ and $\\mathbf{NF}$ takes $\\dot\\delta = \\varpi\\delta'$."
        + (" " + notes.paragraphs["state"] if "state" in notes.paragraphs else "")
        + "\n\n"
    )
    add(
        "The generated code integrates the same equation in physical time, $\\dot{\\mathbf X} = \\mathbf "
        "g(\\mathbf X, \\mathbf u, \\mathbf p)$"
        + (", with $P$ the mesh force" if P is not None else "")
        + (" and $m_e$ the effective mass" if m_e is not None else "")
        + ":\n"
    )
    for s, e in zip(st.state, st.rhs):
        add(display(f"\\frac{{d}}{{dt}}{tex(s)}", e, mesh=True, mass=True))
    add("\n## 6. Linearisation for the natural frequencies\n")
    add(
        f"At ${tex(f_delta)} = \\delta$ and the inputs' means, the undamped system "
        "$\\{\\mathbf M\\}\\ddot{\\mathbf x} + \\mathbf K_{lin}\\mathbf x = 0$ gives the natural frequencies:\n"
    )
    add(display("\\mathbf K_{lin}", red.linear_stiffness, mass=True))
    add(
        "Its eigenvalues equal the non-zero eigenvalues of the unreduced "
        "$\\mathbf M\\ddot{\\mathbf q} + (\\mathbf K + k\\,\\Gamma^T\\Gamma)\\mathbf q = 0$ with $k$ the mean mesh "
        "stiffness (checked by the tests on random parameter sets)."
        + (" " + notes.paragraphs["linearisation"] if "linearisation" in notes.paragraphs else "")
        + "\n"
    )
    return "\n".join(part.rstrip("\n") + "\n" for part in out)

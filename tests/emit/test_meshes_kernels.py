"""The kernels of a model of several meshes (templates/meshes_*.c.j2), on an idler train of two meshes
with backlash (tests/emit/data/idler3.toml) and on planetary4 (eight meshes): they build warning-free;
the plain run's per-mesh statistics and counts are those of its own series; the located run agrees
with the plain one at small steps and with an adaptive solver, and counts each mesh's crossings; the
lanes equal the scalar runs bit for bit; the flow's Phi is the derivative of its X_final; and the
one-mesh models' C is as generated."""

from __future__ import annotations

import ctypes
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from modelgen import build
from tests.conftest import long_checks
from modelgen.resources import generated_dir
from modelgen.declared_values import evaluate_series
from modelgen.derivation_page import derivation_markdown
from modelgen.derive import derive
from modelgen.emit import emit_model
from modelgen.modelfile.loader import load_model_file
from modelgen.regenerate import MODELS_DIR, SHIPPED_MODELS, generate

IDLER = Path(__file__).parent / "data" / "idler3.toml"
BOUND = 1e3


@dataclass
class Built:
    """A generated model of several meshes, built scalar and in lanes, with its default values."""

    name: str
    n: int  # states
    m: int  # meshes
    p: np.ndarray  # the default parameters, shape (n_parameters,)
    series: list  # each input's FourierSeries
    scalar: ctypes.CDLL
    lanes: ctypes.CDLL
    width: int
    source: str

    def coef(self) -> tuple[np.ndarray, int]:
        """Per input [mean, cos_1 .. cos_H, sin_1 .. sin_H], shape (n_inputs, 1 + 2 H), and H."""
        H = max(1, max(s.harmonics for s in self.series))
        rows = np.zeros((len(self.series), 1 + 2 * H))
        for i, s in enumerate(self.series):
            rows[i, 0] = s.mean
            rows[i, 1 : 1 + len(s.cos)] = s.cos
            rows[i, 1 + H : 1 + H + len(s.sin)] = s.sin
        return rows, H

    def u_table(self, steps: int) -> np.ndarray:
        """The inputs at the 2 steps half steps of a mesh period, shape (2 steps, n_inputs)."""
        theta = np.pi * np.arange(2 * steps) / steps
        return np.ascontiguousarray(np.stack([s(theta) for s in self.series], axis=1))

    def backlash(self, p: np.ndarray) -> np.ndarray:
        """Each mesh's half backlash B_m at parameters p, shape (m,)."""
        out = np.zeros(self.m)
        call(self.scalar, "half_backlash", self.name, p, out)
        return out


def _arg(a: object) -> object:
    """A ctypes argument: an array by its data (long for int64, else double), a float as double, an
    int as long, None as NULL."""
    if a is None:
        return None
    if isinstance(a, np.ndarray):
        assert a.flags.c_contiguous
        return a.ctypes.data_as(ctypes.POINTER(ctypes.c_long if a.dtype == np.int64 else ctypes.c_double))
    return ctypes.c_double(a) if isinstance(a, float) else ctypes.c_long(a)


def call(lib: ctypes.CDLL, function: str, name: str, *args: object) -> int:
    """The return code of NAME_function(*args) in lib."""
    f = getattr(lib, f"{name}_{function}")
    f.restype = ctypes.c_int
    return f(*map(_arg, args))


def _build(path: Path, folder: Path) -> Built:
    """The model of a model file, derived, emitted (its C kept in folder) and built."""
    spec = load_model_file(path)
    model = derive(spec)
    emitted = emit_model(model, derivation_markdown(model), model_file=path.name)
    files = dict(emitted.files)
    (folder / f"{spec.name}.c").write_bytes(files[f"{spec.name}.c"])
    return _built(spec.name, files)


def _built(name: str, files: dict, lanes: bool = True) -> Built:
    """A generated model's files built twice, with the runtime's flags (so its compile cache is
    shared): the scalar build (-Wall -Wextra -Werror) and the lane build of this CPU's width."""
    source, header = files[f"{name}.c"].decode(), {f"{name}.h": files[f"{name}.h"].decode()}
    info = json.loads(files["model.json"])
    meshes = len(info["meshes"])
    width = build.lane_width()
    scalar = build.load(build.build(source, name, header, build.scalar_flags(meshes)))
    if lanes:
        lanes = build.load(build.build(source, name, header, build.vector_flags(name, width, meshes)))
    else:
        lanes = None  # its lane library is compiled only where a test runs lanes
    p = np.array([q["default"] for q in info["parameters"]], dtype=float)
    values = {q["name"]: q["default"] for q in info["parameters"]}
    series = [evaluate_series(q["series"], values) for q in info["inputs"]]
    return Built(name, len(info["states"]), meshes, p, series, scalar, lanes, width, source)


@pytest.fixture(scope="module")
def idler(tmp_path_factory) -> Built:
    return _build(IDLER, tmp_path_factory.mktemp("idler3"))


@pytest.fixture(scope="module")
def one_backlash(tmp_path_factory) -> Built:
    """idler3 with its second mesh (b) without backlash: a mesh whose weights the model ignores."""
    folder = tmp_path_factory.mktemp("idler3_one_backlash")
    text = IDLER.read_text().replace('nonlinearity = "backlash"\nhalf_backlash = "b_b"\n', "")
    assert text.count("nonlinearity") == 1
    (folder / "idler3.toml").write_text(text)
    return _build(folder / "idler3.toml", folder)


@pytest.fixture(scope="module")
def planetary() -> Built:
    """planetary4 from its committed generated files (`regenerate --check` keeps them its model
    file's: deriving it again here would cost half a minute per test process)."""
    folder = generated_dir() / "planetary4"
    files = {f.name: f.read_bytes() for f in folder.iterdir() if f.is_file()}
    return _built("planetary4", files, lanes=long_checks())


def run(b: Built, X0, p, omega, steps, n_transient, n_record, located=False, stride=1, series=True):
    """The scalar run (run_rk4 or run_rk4_located) at speed omega (rad per unit time)."""
    n, m = b.n, b.m
    h = 2 * math.pi / omega / steps
    out = dict(
        X_final=np.zeros(n),
        poincare=np.zeros((n_record, n)),
        stats=np.zeros(8 * m),
        counts=np.zeros((3 if located else 2) * m + 1, dtype=np.int64),
        series=np.zeros((-(-n_record * steps // stride), n + 2 * m)) if series else None,
    )
    X0 = np.ascontiguousarray(X0, dtype=float)
    p = np.ascontiguousarray(p, dtype=float)
    head = (X0, b.u_table(steps), p) + (b.coef() if located else ())
    tail = (out["X_final"], out["poincare"], out["stats"], out["counts"], out["series"], stride)
    out["code"] = call(
        b.scalar,
        "run_rk4_located" if located else "run_rk4",
        b.name,
        *head,
        steps,
        h,
        n_transient,
        n_record,
        BOUND,
        *tail,
    )
    return out


def run_lanes(b: Built, X0s, ps, omegas, steps, n_transient, n_record, located=False, stride=3):
    """The lane run of b.width lanes: X0s (lanes, n), ps (lanes, n_parameters), omegas (lanes,);
    every stride-th recorded sample kept as each lane's series (None: none)."""
    L, n, m = b.width, b.n, b.m
    series = np.zeros((-(-n_record * steps // stride), n + 2 * m, L)) if stride else None
    h = 2 * math.pi / np.asarray(omegas, dtype=float) / steps
    X_final, poincare = np.zeros((n, L)), np.zeros((n_record, n, L))
    stats, counts = np.zeros((8 * m, L)), np.zeros(((3 if located else 2) * m + 1, L), dtype=np.int64)
    codes = np.zeros(L, dtype=np.int64)
    X0 = np.ascontiguousarray(np.asarray(X0s, dtype=float).T)
    p = np.ascontiguousarray(np.asarray(ps, dtype=float).T)
    table = b.u_table(steps)
    if located:
        coef, H = b.coef()
        args = (X0, table, coef, H, p, np.ascontiguousarray(h), L)
    else:
        args = (X0, table, p, np.ascontiguousarray(h), L)
    code = call(
        b.lanes,
        "run_rk4_lanes_located" if located else "run_rk4_lanes",
        b.name,
        *args,
        steps,
        n_transient,
        n_record,
        BOUND,
        X_final,
        poincare,
        stats,
        counts,
        codes,
        series,
        stride or 1,
    )
    assert code == 0
    return [
        dict(
            X_final=X_final[:, k],
            poincare=poincare[:, :, k],
            stats=stats[:, k],
            counts=counts[:, k],
            code=codes[k],
            series=None if series is None else series[:, :, k],
        )
        for k in range(L)
    ]


def flow(b: Built, X0, p, omega, steps, n_periods):
    """NAME_flow over n_periods mesh periods: X_final, shape (n,), Phi, shape (n, n), and each mesh's
    located crossings, shape (m,)."""
    coef, H = b.coef()
    X_final, Phi, counts = np.zeros(b.n), np.zeros((b.n, b.n)), np.zeros(b.m, dtype=np.int64)
    code = call(
        b.scalar,
        "flow",
        b.name,
        np.ascontiguousarray(X0, dtype=float),
        coef,
        H,
        omega,
        np.ascontiguousarray(p, dtype=float),
        steps,
        n_periods,
        X_final,
        Phi,
        counts,
    )
    assert code == 0
    return X_final, Phi, counts


def expected_figures(b: Built, out, p, steps):
    """stats and counts[:2M] of a run, from its series (stride 1), in numpy."""
    n, m, B = b.n, b.m, b.backlash(p)
    d, F = out["series"][:, n : n + m], out["series"][:, n + m :]
    stats = np.concatenate(
        [
            [
                d[:, k].sum(),
                (d[:, k] ** 2).sum(),
                d[:, k].max(),
                d[:, k].min(),
                F[:, k].sum(),
                (F[:, k] ** 2).sum(),
                F[:, k].max(),
                F[:, k].min(),
            ]
            for k in range(m)
        ]
    )
    periods = d.reshape(-1, steps, m)
    counts = np.concatenate([(np.abs(periods) <= B).any(axis=1).sum(0), (periods < -B).any(axis=1).sum(0)])
    return stats, counts


# idler3 at its defaults (load 0.1, excitation 0.3): Omega 1.0 rattles both meshes (separation in every
# period); at 0.3 under load 0.5 and excitation 0.1 both stay in contact once the transient is over
RATTLE, CONTACT = 1.0, 0.3


def loaded(b: Built) -> np.ndarray:
    """idler3's parameters with load F_m = 0.5 and excitation F_a = 0.1."""
    p = b.p.copy()
    p[7], p[8] = 0.5, 0.1
    return p


def test_the_model_has_two_meshes_and_builds_without_warnings(idler, one_backlash):
    assert (idler.n, idler.m) == (6, 2)
    assert "#define IDLER3_N_MESHES 2" in idler.source
    assert np.array_equal(idler.backlash(idler.p), [1.0, 0.8])
    assert np.array_equal(one_backlash.backlash(one_backlash.p), [1.0, 0.0])
    assert "side[1] = IDLER3_ABOVE;  /* b: no backlash */" in one_backlash.source


@pytest.mark.parametrize("omega", [RATTLE, CONTACT])
def test_plain_run_statistics_and_counts_are_those_of_its_series(idler, omega):
    steps, n_record = 64, 20
    p = idler.p if omega == RATTLE else loaded(idler)
    out = run(idler, np.zeros(6), p, omega, steps, 100, n_record)
    assert out["code"] == 0 and out["counts"][4] == 120
    stats, counts = expected_figures(idler, out, p, steps)
    assert np.allclose(out["stats"], stats, rtol=1e-12, atol=0)
    assert np.array_equal(out["stats"][[2, 3, 6, 7, 10, 11, 14, 15]], stats[[2, 3, 6, 7, 10, 11, 14, 15]])
    assert np.array_equal(out["counts"][:4], counts)
    # the series' deflections and forces are the exported functions' at its states
    table = idler.u_table(steps)
    for row, k in ((0, 0), (37, 37), (n_record * steps - 1, steps - 1)):
        d, F = np.zeros(2), np.zeros(2)
        x = np.ascontiguousarray(out["series"][row, :6])
        call(idler.scalar, "mesh_deflection", "idler3", x, table[2 * k], p, d)
        call(idler.scalar, "mesh_force", "idler3", x, table[2 * k], p, F)
        assert np.array_equal(out["series"][row, 6:], np.concatenate([d, F]))
    assert np.array_equal(out["poincare"][-1], out["X_final"])
    strided = run(idler, np.zeros(6), p, omega, steps, 100, n_record, stride=7)
    assert np.array_equal(strided["series"], out["series"][::7])
    if omega == RATTLE:
        assert (out["counts"][:2] == n_record).all()  # both meshes separate
    else:
        assert (out["counts"][:4] == 0).all()


def test_located_run_agrees_with_the_plain_run_at_small_steps(idler):
    plain = run(idler, np.zeros(6), idler.p, RATTLE, 4096, 10, 2, series=False)
    located = run(idler, np.zeros(6), idler.p, RATTLE, 4096, 10, 2, located=True, series=False)
    assert np.allclose(
        located["X_final"], plain["X_final"], rtol=0, atol=1e-7 * np.abs(plain["X_final"]).max()
    )
    assert np.array_equal(located["counts"][:5], plain["counts"])


@pytest.mark.parametrize("which", ["idler", "one_backlash"])
def test_located_run_matches_an_adaptive_solver_through_impacts(which, request):
    idler = request.getfixturevalue(which)
    omega, periods = RATTLE, 6
    coef, H = idler.coef()

    def rhs(t, x):
        u = np.ascontiguousarray([s(omega * t) for s in idler.series])
        dx = np.zeros(6)
        call(idler.scalar, "rhs", "idler3", np.ascontiguousarray(x), u, idler.p, dx)
        return dx

    T = periods * 2 * math.pi / omega
    ref = solve_ivp(rhs, (0.0, T), np.zeros(6), method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    located = run(idler, np.zeros(6), idler.p, omega, 1024, 0, periods, located=True)
    # impacts on every mesh with backlash, none counted on a mesh without
    assert np.array_equal(located["counts"][5:] > 0, idler.backlash(idler.p) > 0)
    assert np.allclose(located["X_final"], ref, rtol=0, atol=1e-8 * np.abs(ref).max())
    plain = run(idler, np.zeros(6), idler.p, omega, 1024, 0, periods)
    # locating the crossings is what makes the step of this size this accurate
    assert np.abs(plain["X_final"] - ref).max() > 10 * np.abs(located["X_final"] - ref).max()


def test_located_run_counts_each_meshes_crossings(idler):
    out = run(idler, np.zeros(6), idler.p, RATTLE, 128, 20, 10, located=True)
    assert out["code"] == 0 and out["counts"][4] == 30
    assert (out["counts"][:2] == 10).all() and (out["counts"][5:] > 0).all()
    stats, counts = expected_figures(idler, out, idler.p, 128)
    assert np.array_equal(out["counts"][:4], counts)
    quiet = run(idler, np.zeros(6), loaded(idler), CONTACT, 128, 100, 10, located=True, series=False)
    assert (quiet["counts"][5:] == 0).all()  # in contact once the transient is over


def _lane_inputs(b: Built, shared: bool, seed: int):
    rng = np.random.default_rng(seed)
    L = b.width
    omegas = np.linspace(0.3, 1.4, L)
    X0s = rng.normal(scale=0.5, size=(L, b.n))
    ps = np.tile(b.p, (L, 1))
    if not shared:
        ps[:, -2] = np.linspace(0.05, 0.6, L)  # F_m
        ps[:, 5] = np.linspace(0.6, 1.2, L)  # b_a
    return X0s, ps, omegas


@pytest.mark.parametrize("located", [False, True])
@pytest.mark.parametrize("shared", [True, False])
@pytest.mark.parametrize("which", ["idler", "one_backlash"])
def test_every_lane_equals_its_scalar_run_bit_for_bit(which, located, shared, request):
    idler = request.getfixturevalue(which)
    X0s, ps, omegas = _lane_inputs(idler, shared, 3)
    if idler.width > 2:
        X0s[1, 0] = 5e3  # leaves the bound in its first period; the others go on
    steps = 96
    together = run_lanes(idler, X0s, ps, omegas, steps, 12, 6, located=located)
    crossings = 0
    for x, q, w, lane in zip(X0s, ps, omegas, together):
        alone = run(idler, x, q, w, steps, 12, 6, located=located, stride=3)
        assert lane["code"] == alone["code"]
        assert np.array_equal(lane["counts"], alone["counts"])
        assert np.array_equal(lane["X_final"], alone["X_final"])
        # the series: every row the scalar run wrote (one that left the bound wrote those of its
        # first period, the lane the same; the rest stay as they were)
        assert np.array_equal(lane["series"], alone["series"])
        if alone["code"] == 0:
            assert np.array_equal(lane["poincare"], alone["poincare"])
            assert np.array_equal(lane["stats"], alone["stats"])
            crossings += alone["counts"][5:].sum() if located else 0
    if idler.width > 2:
        assert together[1]["code"] == 2 and together[1]["counts"][4] == 0
    assert not located or crossings > 0


def test_flow_phi_is_the_derivative_of_x_final(idler):
    x0 = np.array([0.1, -0.3, 0.2, 0.0, 0.05, -0.1])
    steps, periods = 256, 2
    X, Phi, counts = flow(idler, x0, idler.p, RATTLE, steps, periods)
    assert (counts > 0).all()
    located = run(idler, x0, idler.p, RATTLE, steps, periods, 0, located=True, series=False)
    assert np.allclose(X, located["X_final"], rtol=0, atol=1e-12 * np.abs(X).max())
    eps = 1e-6
    fd = np.zeros((6, 6))
    for j in range(6):
        e = np.zeros(6)
        e[j] = eps
        fd[:, j] = (
            flow(idler, x0 + e, idler.p, RATTLE, steps, periods)[0]
            - flow(idler, x0 - e, idler.p, RATTLE, steps, periods)[0]
        ) / (2 * eps)
    assert np.allclose(Phi, fd, rtol=0, atol=1e-6 * np.abs(Phi).max())


def test_planetary4_builds_and_its_plain_run_is_its_series(planetary):
    assert (planetary.n, planetary.m) == (42, 8)
    omega = 2 * math.pi * 4000.0 * 26 * 94 / 120 / 60  # the mesh frequency at 4000 rpm of the sun
    steps = 64
    out = run(planetary, np.zeros(42), planetary.p, omega, steps, 10, 4)
    assert out["code"] == 0
    stats, counts = expected_figures(planetary, out, planetary.p, steps)
    assert np.allclose(out["stats"], stats, rtol=1e-11, atol=0)
    assert np.array_equal(out["counts"][:16], counts)


def test_planetary4_located_run_converges_and_counts_planets_in_phase_alike(planetary):
    """From rest (every mesh in its gap) into contact: the located run's error falls as RK4's, and
    planets 1 and 3 (2 and 4), in phase, move alike (to round-off: their constants differ in the
    last bits), so their meshes' deflections agree to 1e-9 of B and their crossings count alike but
    for grazing pairs. At 4000 rpm the sun meshes graze B: the deflection stays within 3e-6 B of B
    for several steps, and whether it dips across and back inside a step is round-off's choice
    (seen as the emission's association changed, 2026-12-17: 11 or 15 crossings at 2048 steps). So
    the twins' counts may differ by whole in-and-out pairs, at most two, never by one crossing."""
    omega = 2 * math.pi * 4000.0 * 26 * 94 / 120 / 60
    runs = {
        steps: run(planetary, np.zeros(42), planetary.p, omega, steps, 0, 3, located=True)
        for steps in (256, 512, 2048)
    }
    ref = runs[2048]["X_final"]
    coarse, fine = (np.abs(runs[s]["X_final"] - ref).max() for s in (256, 512))
    assert coarse > 8 * fine and fine < 1e-5 * np.abs(ref).max()
    B = 10e-6  # the model's half backlash, sun and ring meshes alike
    for out in runs.values():
        crossings, X, series = out["counts"][17:], out["X_final"], out["series"]
        assert (crossings > 0).all()
        planets13 = np.abs(X[[9, 13, 17, 30, 34, 38]] - X[[11, 15, 19, 32, 36, 40]]).max()
        assert planets13 < 1e-9 * np.abs(X[9:21]).max()
        deflections = series[:, 42:50]
        assert np.abs(deflections[:, [0, 1, 4, 5]] - deflections[:, [2, 3, 6, 7]]).max() < 1e-9 * B
        differ = crossings[[0, 1, 4, 5]] - crossings[[2, 3, 6, 7]]
        assert (differ % 2 == 0).all() and np.abs(differ).max() <= 4
    assert np.array_equal(runs[512]["counts"][21:], runs[2048]["counts"][21:])  # the ring meshes


def _lanes_equal_scalar_runs(built: Built, located: bool, periods: tuple[int, int]) -> None:
    """Every lane of a planetary set (its planets a loop in the scalar build, the same text unrolled
    in the lanes) equals its scalar run bit for bit, plain and located, each lane its own speed and
    sun torque."""
    L, steps, n, m = built.width, 64, built.n, built.m
    rpm = np.linspace(2000.0, 9000.0, L)
    omegas = 2 * math.pi * rpm * 26 * 94 / 120 / 60
    X0s = np.zeros((L, n))
    ps = np.tile(built.p, (L, 1))
    ps[:, -1] = np.linspace(5.0, 80.0, L)  # T_s, each lane's own
    together = run_lanes(built, X0s, ps, omegas, steps, *periods, located=located)
    crossings = 0
    for x, q, w, lane in zip(X0s, ps, omegas, together):
        alone = run(built, x, q, w, steps, *periods, located=located, stride=3)
        assert lane["code"] == alone["code"] == 0
        for key in ("X_final", "poincare", "stats", "counts", "series"):
            assert np.array_equal(lane[key], alone[key]), key
        crossings += alone["counts"][2 * m + 1 :].sum() if located else 0
    assert not located or crossings > 0


@pytest.mark.skipif(
    not long_checks(),
    reason="long check (MODELGEN_LONG=1): compiling planetary4's lane library; CI's short version is "
    "test_planetary3_lanes_equal_the_scalar_runs_bit_for_bit",
)
@pytest.mark.parametrize("located", [False, True])
def test_planetary4_lanes_equal_the_scalar_runs_bit_for_bit(planetary, located):
    _lanes_equal_scalar_runs(planetary, located, (4, 3))


@pytest.fixture(scope="module")
def planetary3_lanes() -> Built:
    folder = generated_dir() / "planetary3"
    return _built("planetary3", {f.name: f.read_bytes() for f in folder.iterdir() if f.is_file()})


@pytest.mark.parametrize("located", [False, True])
def test_planetary3_lanes_equal_the_scalar_runs_bit_for_bit(planetary3_lanes, located):
    """The short version of the planetary4 check: 3 planets (its lane library compiles in ~6 s)."""
    _lanes_equal_scalar_runs(planetary3_lanes, located, (2, 2))


@pytest.mark.parametrize("name", ["spur", "facegear", "facegear8"])
def test_one_mesh_models_render_their_generated_c(name):
    """The one-mesh kernels are untouched: the rendered C is generated/NAME's but for the input hash
    (which the new templates enter)."""
    emitted = generate(SHIPPED_MODELS[name](), MODELS_DIR / name / "model.toml")
    shipped = (MODELS_DIR.parent.parent / "generated" / name / f"{name}.c").read_text().splitlines()
    rendered = dict(emitted.files)[f"{name}.c"].decode().splitlines()
    assert len(rendered) == len(shipped)
    differ = [(a, b) for a, b in zip(rendered, shipped) if a != b]
    assert len(differ) in (0, 2)  # the input hash's two lines, where generated/ is older than the source
    assert all(
        emitted.input_hash in a and re.sub(r"[0-9a-f]{64}", emitted.input_hash, b) == a for a, b in differ
    )

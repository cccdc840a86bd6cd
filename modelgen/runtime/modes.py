"""The linearised model: mass, stiffness and damping matrices, natural frequencies, and the mesh
deflection's coefficients.

`ModelModes` is the part of `Model` that computes them (a room of its own: `Model` inherits it); it
reads the model's `backend`, `state_names`, `mean_input_vector` and `parameter_vector`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from modelgen.errors import ModelgenError

if TYPE_CHECKING:
    from modelgen.backends import CasadiBackend, CBackend


class ModelModes:
    """The linearised model's methods of `Model`: matrices, natural frequencies, mesh deflection."""

    # what it reads of the Model it is part of (and the highest natural frequency, once computed)
    name: str
    state_names: tuple[str, ...]
    backend: CBackend | CasadiBackend
    _highest: float | None = None
    _neutral: np.ndarray | None = None  # the rigid-body directions, once computed
    # and its mean_input_vector (ModelInputs) and parameter_vector (Model)

    @property
    def highest_natural_frequency(self) -> float:
        """The highest of `natural_frequencies` in Hz (per unit time), computed once.

        Returns
        -------
        float
            What sets the RK4 step (`modelgen.simulate.steps_per_period`).

        Examples
        --------
        >>> import modelgen
        >>> round(modelgen.load_model(case="unmodified").highest_natural_frequency, 1)
        10422.7
        """
        if self._highest is None:
            self._highest = float(self.natural_frequencies()[-1])
        return self._highest

    def mesh_deflection_coefficients(self, u, p) -> tuple[np.ndarray, float]:
        """(c, d) of delta = c . X + d at inputs u and parameters p: the mesh deflection is affine
        in the state (delta = Gamma q), so n + 1 evaluations give it exactly.

        Parameters
        ----------
        u : ndarray, shape (n_inputs,)
            Inputs, in the generated code's input order (as `input_vector` gives them).
        p : ndarray, shape (n_parameters,)
            Parameter values, in the generated code's parameter order (as `parameter_vector`
            gives them).

        Returns
        -------
        c : ndarray, shape (n_states,)
            The mesh deflection's coefficient of each state, in `state_names` order.
        d : float
            Its value at the zero state.

        Examples
        --------
        >>> import modelgen
        >>> spur = modelgen.load_model(model="spur")
        >>> c, d = spur.mesh_deflection_coefficients(spur.mean_input_vector(), spur.parameter_vector(0.1))
        >>> c.tolist(), d  # delta is the state's first entry
        ([1.0, 0.0], 0.0)
        """
        n = len(self.state_names)
        d = float(np.ravel(self.backend("mesh_deflection", np.zeros(n), u, p))[0])
        c = np.array([float(np.ravel(self.backend("mesh_deflection", e, u, p))[0]) for e in np.eye(n)]) - d
        return c, d

    def mesh_deflection_rows(self, u, p) -> tuple[np.ndarray, np.ndarray]:
        """(G, d) of every mesh's deflection delta = G X + d at inputs u and parameters p (the
        meshes in the model's order; one row for a one-mesh model), by n + 1 evaluations.

        Parameters
        ----------
        u : ndarray, shape (n_inputs,)
            Inputs, in the generated code's input order.
        p : ndarray, shape (n_parameters,)
            Parameter values, in the generated code's parameter order.

        Returns
        -------
        G : ndarray, shape (n_meshes, n_states)
            Each mesh's coefficient of each state.
        d : ndarray, shape (n_meshes,)
            The deflections at the zero state.
        """
        n = len(self.state_names)
        d = np.ravel(self.backend("mesh_deflection", np.zeros(n), u, p)).astype(float)
        G = np.array([np.ravel(self.backend("mesh_deflection", e, u, p)) for e in np.eye(n)]).T - d[:, None]
        return G, d

    def neutral_directions(self) -> np.ndarray:
        """The state directions along which the model is free to move without force: the rigid-body
        modes of its linearised system (K phi = 0: the sun and carrier of Lin & Parker's set, free
        in torsion), as position shifts. Along them the flow is neutral (a Floquet multiplier of
        exactly 1), which `modelgen.orbits` removes from the monodromy matrix so that periodic
        orbits stay isolated. Computed once per model.

        Returns
        -------
        ndarray, shape (n_states, k)
            Orthonormal columns, k the number of rigid-body modes (0 for most models).
        """
        if self._neutral is None:
            M, K, _ = self.linear_matrices()
            n = M.shape[0]
            lam, phi = np.linalg.eig(np.linalg.solve(M, K))
            scale = max(float(np.max(np.abs(lam))), 1e-300)
            rigid = np.abs(lam) <= 1e-12 * scale
            positions = np.real(phi[:, rigid])
            basis = np.zeros((2 * n, positions.shape[1]))
            if positions.shape[1]:
                q, _ = np.linalg.qr(positions)
                basis[:n] = q
            self._neutral = basis
        return self._neutral

    def linear_matrices(self, u=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """({M}, K_lin, C_lin) at inputs u (default: k_0 and the mean arm).

        The mass, stiffness and damping matrices of the system linearised at zero load, in the
        order of the generalised coordinates (the first half of `state_names`).

        Parameters
        ----------
        u : array_like, shape (n_inputs,), optional
            Inputs, in the generated code's input order (default: `mean_input_vector`).

        Returns
        -------
        tuple of ndarray, each shape (n, n)
            M, K_lin and C_lin, n the number of generalised coordinates.

        Examples
        --------
        >>> import modelgen
        >>> M, K, C = modelgen.load_model(model="spur").linear_matrices()
        >>> M.tolist(), K.tolist(), C.tolist()
        ([[1.0]], [[1.0]], [[0.1]])
        >>> [m.shape for m in modelgen.load_model(case="unmodified").linear_matrices()]
        [(5, 5), (5, 5), (5, 5)]
        """
        u = self.mean_input_vector() if u is None else np.asarray(u, dtype=float)
        p = self.parameter_vector(0.0)
        return tuple(
            np.atleast_2d(self.backend(f"{m}_matrix", u, p)) for m in ("mass", "stiffness", "damping")
        )

    def natural_frequencies(self) -> np.ndarray:
        """Undamped natural frequencies in Hz (per unit time), ascending, of the system linearised at
        the inputs' means (k_0, the mean arm); a rigid-body mode (a free drivetrain rotation) is 0.

        Returns
        -------
        ndarray, shape (n,)
            One frequency per generalised coordinate, from the eigenvalues of M^-1 K_lin
            (`linear_matrices`).

        Raises
        ------
        ModelgenError
            Where the matrices are not finite, the mass matrix is singular, or the system is not a
            stable undamped oscillator.

        Examples
        --------
        >>> import modelgen
        >>> face = modelgen.load_model(case="unmodified")
        >>> face.natural_frequencies().round(1).tolist()
        [966.9, 1294.7, 6502.9, 7051.0, 10422.7]
        """
        M, K, _ = self.linear_matrices()
        if not (np.all(np.isfinite(M)) and np.all(np.isfinite(K))):
            raise ModelgenError(
                f"model '{self.name}': the mass or stiffness matrix is not finite at these parameter values "
                "(a value too large or too small for double precision?)"
            )
        condition = np.linalg.cond(M)
        if not np.isfinite(condition) or condition > 1e12:
            weakest = self.state_names[int(np.argmin(np.abs(np.diag(M))))]
            raise ModelgenError(
                f"model '{self.name}': the mass matrix is singular to working precision (condition number "
                f"{condition:.3g}; smallest along '{weakest}'): check the masses and inertias"
            )
        eigenvalues = np.linalg.eigvals(np.linalg.solve(M, K))
        scale = np.max(np.abs(eigenvalues))
        rigid = np.abs(eigenvalues) <= 1e-12 * scale
        if np.max(np.abs(eigenvalues.imag)) > 1e-9 * scale or np.any((eigenvalues.real <= 0) & ~rigid):
            raise ModelgenError(
                f"the linearised system is not a stable undamped oscillator: eigenvalues {eigenvalues}"
            )
        return np.sort(np.sqrt(np.where(rigid, 0.0, eigenvalues.real))) / (2.0 * math.pi)

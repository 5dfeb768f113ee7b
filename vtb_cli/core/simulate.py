"""One vehicle crossing one structure: wheel forces, moving loads, Newmark, output histories.

The interaction is uncoupled (seed paper section 2.5): the vehicle runs on a rigid track over the
irregularity; its contact forces then move over the structure. t = 0 when the leading axle is
at x = 0; wheel j is at x_j = v t - d_j and loads the structure only while it lies on the loaded
line. The structure starts in static equilibrium under the loads present at t = 0.

Glossary: v speed [m/s]; dt time step [s]; P wheel forces [N] (down +); u, v, a at the output
points [m], [m/s], [m/s^2] (down +).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import newmark
from .irregularity import Profile, Smooth
from .structure import Structure
from .vehicle import Wheels


class Vehicle(Protocol):
    @property
    def wheels(self) -> Wheels: ...

    def static_wheel_loads(self) -> np.ndarray: ...

    def contact_forces(self, t: np.ndarray, speed: float, profile: Profile,
                       beta: float = 0.25, gamma: float = 0.5) -> np.ndarray: ...


@dataclass(frozen=True)
class Analysis:
    speed: float  # [m/s]
    dt: float  # [s]
    t_end: float  # [s]
    beta: float = 0.25
    gamma: float = 0.5

    @property
    def n_steps(self) -> int:
        return int(np.ceil(self.t_end / self.dt - 1e-9))

    @property
    def t(self) -> np.ndarray:
        return np.arange(self.n_steps + 1) * self.dt


@dataclass(frozen=True)
class Response:
    """Histories at the output points; rows are time steps."""

    t: np.ndarray  # (n_t,) [s]
    x_out: np.ndarray  # (n_out,) [m]
    u: np.ndarray  # (n_t, n_out) [m], down +
    v: np.ndarray  # (n_t, n_out) [m/s]
    a: np.ndarray  # (n_t, n_out) [m/s^2]
    wheel_forces: np.ndarray  # (n_t, n_wheels) [N], down +
    wheels: Wheels
    static: np.ndarray  # (n_t, n_out) [m]: quasi-static response to the static wheel loads

    @property
    def axle_forces(self) -> np.ndarray:
        """(n_t, n_axles) [N]: the wheel forces summed per axle."""
        out = np.zeros((self.t.size, self.wheels.n_axles))
        np.add.at(out.T, self.wheels.axle, self.wheel_forces.T)
        return out


def load_matrix(structure: Structure, t: np.ndarray, speed: float, d: np.ndarray,
                P: np.ndarray) -> sp.csc_matrix:
    """Consistent nodal loads of moving point forces, sparse (n_dof, n_t) [N].

    Column k holds sum_j P_kj N(x_j(t_k)) over the wheels on the loaded line, N the Hermite
    shape functions of the element containing x_j (paper eq. 8).
    """
    x = speed * t[:, None] - d[None, :]
    lo, hi = structure.extent(structure.load_line)
    on = (x >= lo) & (x <= hi)
    idx, N = structure.interpolation(structure.load_line, np.clip(x, lo, hi))
    vals = N * (P * on)[..., None]
    cols = np.broadcast_to(np.arange(t.size)[:, None, None], idx.shape)
    keep = (idx >= 0) & (vals != 0)
    return sp.csc_matrix(
        (vals[keep], (idx[keep], cols[keep])), shape=(structure.n_dof, t.size)
    )


def simulate(structure: Structure, vehicle: Vehicle, analysis: Analysis,
             x_out: np.ndarray, profile: Profile = Smooth(), output_line: str = "bridge",
             integrator=None) -> Response:
    """Solve one crossing; see the module docstring for the conventions.

    ``integrator`` has the signature of :func:`vtb_cli.core.newmark.integrate` (the reference
    step-by-step Newmark by default).
    """
    integrate = integrator or newmark.integrate
    t = analysis.t
    wheels = vehicle.wheels
    P = vehicle.contact_forces(t, analysis.speed, profile, analysis.beta, analysis.gamma)
    F = load_matrix(structure, t, analysis.speed, wheels.d, P)
    S = structure.output_matrix(output_line, np.asarray(x_out, float))
    lu = spla.splu(sp.csc_matrix(structure.K))
    f0 = F[:, [0]].toarray().ravel()
    u0 = lu.solve(f0) if np.any(f0) else None
    h = integrate(structure.M, structure.C, structure.K, F, analysis.n_steps, analysis.dt,
                  analysis.beta, analysis.gamma, u0=u0, S=S)
    # quasi-static reference by reciprocity: influence vectors G = K^-1 S^T
    G = lu.solve(np.ascontiguousarray(S.T.toarray()))
    W = np.broadcast_to(vehicle.static_wheel_loads(), P.shape)
    Fs = load_matrix(structure, t, analysis.speed, wheels.d, W)
    static = np.asarray((Fs.T @ G))
    return Response(t=t, x_out=np.atleast_1d(np.asarray(x_out, float)), u=h.u, v=h.v, a=h.a,
                    wheel_forces=P, wheels=wheels, static=static)

"""Type stubs of the compiled module switchblade._core (crates/sb-py/src). Hand-written: keep in
step with the Rust signatures.

Shapes are given in the docstrings; every array is float64 unless stated. Array arguments accept
anything numpy.asarray converts; a wrong shape raises TypeError."""

import os

from typing import Any, Dict, List, Literal, Optional, Tuple, Union, final, overload

from typing_extensions import Self, TypeAlias

import numpy as np
import numpy.typing as npt

__version__: str

__all__ = [
    "__version__",
    "ParamError",
    "EquilibriumError",
    "DesignError",
    "ConfigError",
    "EdgeError",
    "PlanError",
    "plan",
    "decode_telemetry",
    "transfer",
    "excite",
    "identify",
    "Params",
    "Equilibrium",
    "mass_matrix",
    "bias_vector",
    "input_matrix",
    "motor_torque",
    "friction_force",
    "applied_force",
    "kinetic_energy",
    "potential_energy",
    "projected_dynamics",
    "null_space_basis",
    "no_slip_residual",
    "impact",
    "reduced_dynamics",
    "full_state",
    "tread_position",
    "pose",
    "equilibrium",
    "equilibrium_at_w",
    "horizontal_equilibrium",
    "sin_theta_star",
    "com_offset",
    "feasible_w_range",
    "Design",
    "GainSchedule",
    "linearize",
    "augment",
    "c2d",
    "dlqr",
    "bryson_weights",
    "design",
    "schedule",
    "integral_output",
    "dlqe",
    "dare",
    "climb_reference",
    "climb_phi_range",
    "FrictionCompensator",
    "EncoderEstimator",
    "ComplementaryFilter",
    "LowPass",
    "InertialEstimator",
    "generate_edges",
    "encoder_fault_names",
    "simulate",
    "_summarize",
    "_sweep_rayon",
    "MODE_NAMES",
]

_FloatArray: TypeAlias = npt.NDArray[np.float64]
_ArrayLike: TypeAlias = npt.ArrayLike
_Mode: TypeAlias = Literal["NS", "T", "C", "TC"]
_Law: TypeAlias = Literal["coulomb", "smooth", "off"]
_Variant: TypeAlias = Literal["consistent", "paper"]
_Method: TypeAlias = Literal["doubling", "recursion"]

# --- exceptions (all ValueError subclasses, carrying the Rust message) -------------------------

class ParamError(ValueError):
    """A physical parameter failed validation (negative mass, NaN, ...)."""

class EquilibriumError(ValueError):
    """No static equilibrium at the requested pose (eq 17), or a non-finite input."""

class DesignError(ValueError):
    """The design failed: invalid setting, singular matrix, Riccati not converged, norm unreachable."""

class ConfigError(ValueError):
    """An estimator or friction-compensator setting is outside its domain."""

class EdgeError(ValueError):
    """An encoder edge was rejected; the estimator state is untouched."""

class PlanError(ValueError):
    """No climb was planned: an impossible stair, a bad planner setting, or no path."""

# --- parameters (Table I) -------------------------------------------------------------------

@final
class Params:
    """Table I of the paper plus g and the tread length, validated. ``Params(**overrides)``
    replaces values by their paper names (``m_C=4.0``) and ``normal_force="paper"|"static"``.
    Raises ParamError (a ValueError) for a bad value, TypeError for an unknown name or a
    non-number. Immutable, comparable, picklable."""

    def __new__(cls, **overrides: Union[float, str]) -> Self: ...
    def __getnewargs_ex__(self) -> Tuple[Tuple[Any, ...], Dict[str, Any]]: ...
    m_C: float
    """Chassis mass [kg] (3.662)."""
    m_T: float
    """Mass of the tread assemblies [kg] (1.828)."""
    m_S: float
    """Mass of the sprockets [kg] (0.090)."""
    L_C: float
    """Chassis centre of mass to pivot [m] (0.122)."""
    L_T: float
    """Tread-assembly centre of mass to pivot [m] (0.126)."""
    r: float
    """Sprocket radius [m] (0.066)."""
    rho: float
    """Step-edge radius [m] (0.011)."""
    mu_k: float
    """Kinetic tread friction coefficient (0.216)."""
    mu_s: float
    """Static tread friction coefficient (defaults to mu_k)."""
    c_T: float
    """Chassis joint Coulomb friction [N m] (2.261)."""
    c_s: float
    """Chassis joint stiction bound [N m] (defaults to c_T)."""
    sigma_S: float
    """Sprocket motor stall torque [N m] (4.127)."""
    zeta_S: float
    """Sprocket motor back-EMF damping [N m s] (0.187)."""
    sigma_T: float
    """Tread-assembly motor stall torque [N m] (31.595)."""
    zeta_T: float
    """Tread-assembly motor back-EMF damping [N m s] (13.478)."""
    J_SM: float
    """Sprocket motor inertia [kg m^2] (0.002)."""
    J_TM: float
    """Tread-assembly motor inertia [kg m^2] (0.645)."""
    J_C: float
    """Chassis inertia [kg m^2] (0.065)."""
    J_T: float
    """Tread-assembly inertia [kg m^2] (0.022)."""
    J_S: float
    """Sprocket inertia [kg m^2] (0.001)."""
    g: float
    """Gravity [m/s^2] (9.81)."""
    tread_length: float
    """Tread run from the sprocket end [m] (0.252 = 2 L_T)."""
    @property
    def normal_force(self) -> Literal["paper", "static"]: ...
    @property
    def m(self) -> float:
        """Total mass m_S + m_T + m_C [kg]."""
    @property
    def r_rho(self) -> float:
        """r + rho [m]."""
    @staticmethod
    def from_file(path: Union[str, "os.PathLike[str]"]) -> "Params":
        """Parameters from a TOML parameter file (as written by ``switchblade ident`` or
        ``to_file``); missing keys keep Table I. ValueError for an unreadable file or bad line."""
    def to_file(self, path: Union[str, "os.PathLike[str]"], header: str = "") -> None:
        """Writes the parameters as a file ``from_file`` and the CLI's ``--params`` read."""
    @staticmethod
    def names() -> List[str]:
        """The scalar parameter names, in the paper's spelling."""
    def replace(self, **overrides: Union[float, str]) -> "Params":
        """A validated copy with some values replaced."""
    def to_dict(self) -> Dict[str, Union[float, str]]:
        """Every value by name, plus normal_force."""

# --- model (section II) ---------------------------------------------------------------------

@final
class Equilibrium:
    """A point of the equilibrium manifold (eqs 15-17)."""

    @property
    def w(self) -> float:
        """w* [m]."""
    @property
    def phi(self) -> float:
        """phi* [rad]."""
    @property
    def alpha(self) -> float:
        """alpha* [rad]."""
    @property
    def theta(self) -> float:
        """theta* [rad] (eq 17)."""
    @property
    def u1(self) -> float:
        """u1* (eq 15)."""
    @property
    def u2(self) -> float:
        """u2* (eq 16)."""
    @property
    def u(self) -> _FloatArray:
        """(u1*, u2*), (2,)."""
    @property
    def x(self) -> _FloatArray:
        """x* = (phi*, alpha*, theta*, 0, 0, 0), (6,)."""
    @property
    def q(self) -> _FloatArray:
        """q* = (w*, phi*, alpha*, theta*), (4,)."""
    @property
    def within_torque_limits(self) -> bool:
        """|u1*|, |u2*| <= 1."""

def mass_matrix(params: Params, q: _ArrayLike) -> _FloatArray:
    """M(q) (4, 4) of eq (1), q = (w, phi, alpha, theta) (4,)."""

def bias_vector(params: Params, q: _ArrayLike, qd: _ArrayLike) -> _FloatArray:
    """F(q, qd) (4,) of eq (1): Coriolis, centrifugal and gravity terms."""

def input_matrix() -> _FloatArray:
    """B (4, 2) of eq (4)."""

def motor_torque(params: Params, u: _ArrayLike, qd: _ArrayLike) -> _FloatArray:
    """tau = Sigma u - Z(qd) (2,) [N m] (eq 5)."""

def friction_force(params: Params, q: _ArrayLike, qd: _ArrayLike, law: _Law = "coulomb", width: float = 0.01) -> _FloatArray:
    """Coulomb friction dP/dqd (4,) (eqs 2-3); "smooth" uses tanh(v / width)."""

def applied_force(
    params: Params, q: _ArrayLike, qd: _ArrayLike, u: _ArrayLike, law: _Law = "coulomb", width: float = 0.01
) -> _FloatArray:
    """Q = B tau + dP/dqd - F (4,) (eq 6)."""

def kinetic_energy(params: Params, q: _ArrayLike, qd: _ArrayLike) -> float:
    """T [J]."""

def potential_energy(params: Params, q: _ArrayLike) -> float:
    """V [J]."""

def projected_dynamics(
    params: Params,
    mode: _Mode,
    q: _ArrayLike,
    qd: _ArrayLike,
    u: _ArrayLike,
    law: _Law = "coulomb",
    width: float = 0.01,
    normalised: bool = False,
) -> Dict[str, Any]:
    """Projected accelerations (eq 12) and constraint forces (eq 8) in one mode:
    {"qdd": (4,), "no_slip_force": float, "tread_force": float, "chassis_force": float}."""

def null_space_basis(params: Params, mode: _Mode, normalised: bool = False) -> _FloatArray:
    """S_beta (4, dof); normalised=True gives the paper's printed columns (eq 9)."""

def no_slip_residual(params: Params, q: _ArrayLike) -> float:
    """w + r (phi - alpha) + rho (pi/2 - alpha) [m] (eq 7)."""

def impact(params: Params, mode: _Mode, q: _ArrayLike, qd: _ArrayLike) -> _FloatArray:
    """qd after an inelastic re-entry into `mode` (4,) (section III-G)."""

def reduced_dynamics(params: Params, x: _ArrayLike, law: _Law = "coulomb", width: float = 0.01) -> Dict[str, _FloatArray]:
    """{"f": (6,), "f_l": (6,), "gamma": (6, 2)} of eq (19) at x (6,)."""

def full_state(params: Params, x: _ArrayLike) -> Tuple[_FloatArray, _FloatArray]:
    """(q (4,), qd (4,)) of a reduced state x (6,)."""

def tread_position(params: Params, phi: float, alpha: float) -> float:
    """w from eq (7) [m]."""

def pose(params: Params, q: _ArrayLike) -> Dict[str, _FloatArray]:
    """Positions (2,) [m]: sprocket, tread_com, chassis_com, com, contact, tread_start, tread_end."""

def equilibrium(params: Params, phi: float, alpha: float) -> Equilibrium:
    """The equilibrium at (phi*, alpha*) (eqs 15-17). Raises EquilibriumError."""

def equilibrium_at_w(params: Params, w: float, alpha: float) -> Equilibrium:
    """The equilibrium at (w*, alpha*). Raises EquilibriumError."""

def horizontal_equilibrium(params: Params) -> Equilibrium:
    """alpha* = theta* = pi/2 (section III-D)."""

def sin_theta_star(params: Params, w: float, alpha: float) -> float:
    """The arcsin argument of eq (17)."""

def com_offset(params: Params, q: _ArrayLike) -> float:
    """x_com - x_contact [m]; 0 on the manifold."""

def feasible_w_range(params: Params, alpha: float, samples: int = 1001) -> Optional[Tuple[float, float]]:
    """The reachable w* interval within [0, tread_length] at alpha*, or None."""

# --- design (section III) -------------------------------------------------------------------

def linearize(
    params: Params,
    phi: Optional[float] = None,
    alpha: Optional[float] = None,
    variant: _Variant = "consistent",
    *,
    equilibrium: Optional[Equilibrium] = None,
) -> Tuple[_FloatArray, _FloatArray]:
    """(A (6, 6), B (6, 2)) at the equilibrium given by (phi, alpha) or equilibrium=."""

def augment(A: _ArrayLike, B: _ArrayLike) -> Tuple[_FloatArray, _FloatArray]:
    """(A_aug (8, 8), B_aug (8, 2)) of eq (21)."""

def integral_output() -> _FloatArray:
    """C (2, 6) of eq (21)."""

def c2d(
    A: _ArrayLike, B: _ArrayLike, Qc: _ArrayLike, Rc: _ArrayLike, h: float
) -> Tuple[_FloatArray, _FloatArray, _FloatArray, _FloatArray, _FloatArray]:
    """(F, G, Qd, Rd, Nd) of the 8-state, 2-input system (A (8, 8), B (8, 2), Qc (8, 8),
    Rc (2, 2)) with a zero-order hold over h [s] (Van Loan, section III-E)."""

def dlqr(
    A: _ArrayLike,
    B: _ArrayLike,
    Q: _ArrayLike,
    R: _ArrayLike,
    N: Optional[_ArrayLike] = None,
    *,
    method: _Method = "doubling",
    tol: float = 1e-12,
    max_iterations: int = 200000,
) -> Tuple[_FloatArray, _FloatArray, npt.NDArray[np.complex128]]:
    """(K (m, n), S (n, n), E (n,) complex) as python-control's dlqr: u = -K x, S the DARE
    solution, E the eigenvalues of A - B K. Any size; ``method="recursion"`` only for 6 or 8
    states with 2 inputs. TypeError for a wrong shape; DesignError (a ValueError) naming the
    cause: non-finite, R not positive definite, Q - N R^-1 N^T not positive semidefinite, (A, B)
    not stabilizable, (Q, A) not detectable, no convergence."""

def dlqe(
    A: _ArrayLike,
    G: _ArrayLike,
    C: _ArrayLike,
    QN: _ArrayLike,
    RN: _ArrayLike,
    *,
    method: _Method = "doubling",
    tol: float = 1e-12,
    max_iterations: int = 200000,
) -> Tuple[_FloatArray, _FloatArray, npt.NDArray[np.complex128]]:
    """(L (n, ny), P (n, n), E (n,) complex) as python-control's dlqe: L the predictor gain of
    x[k+1] = A x[k] + B u[k] + L (y[k] - C x[k]), P the a-priori error covariance, E the
    eigenvalues of A - L C. Any size (``method="recursion"`` up to 8 states and 8 measurements).
    TypeError for a wrong shape; DesignError naming the cause ((C, A) not detectable, the noise
    not exciting an unstable mode, RN not positive definite, ...)."""

def dare(
    A: _ArrayLike,
    B: _ArrayLike,
    Q: _ArrayLike,
    R: _ArrayLike,
    S: Optional[_ArrayLike] = None,
    E: Optional[_ArrayLike] = None,
) -> Tuple[_FloatArray, npt.NDArray[np.complex128], _FloatArray]:
    """(X (n, n), L (n,) complex, G (m, n)) as python-control's dare: X the stabilizing solution
    of X = A^T X A - (A^T X B + S)(B^T X B + R)^-1 (B^T X A + S^T) + Q, L the eigenvalues of
    A - B G, G = (B^T X B + R)^-1 (B^T X A + S^T). Any size; E must be None or the identity.
    TypeError for a wrong shape; DesignError naming the cause, as dlqr."""

def bryson_weights(
    state_excursions: Optional[_ArrayLike] = None, input_excursions: Optional[_ArrayLike] = None
) -> Tuple[_FloatArray, _FloatArray]:
    """(Qc (8, 8), Rc (2, 2)) by Bryson's rule; default excursions of section III-D."""

@final
class Design:
    """A design at one equilibrium and everything that produced it."""

    @property
    def K(self) -> _FloatArray:
        """The paper's gain (2, 8): u_tilde = K x_bar."""
    @property
    def K_lqr(self) -> _FloatArray:
        """python-control's gain (2, 8): u = -K x (= -self.K)."""
    @property
    def equilibrium(self) -> Equilibrium: ...
    @property
    def A(self) -> _FloatArray:
        """(6, 6)."""
    @property
    def B(self) -> _FloatArray:
        """(6, 2)."""
    @property
    def A_aug(self) -> _FloatArray:
        """(8, 8)."""
    @property
    def B_aug(self) -> _FloatArray:
        """(8, 2)."""
    @property
    def Qc(self) -> _FloatArray:
        """(8, 8)."""
    @property
    def Rc(self) -> _FloatArray:
        """(2, 2), after r_scale."""
    @property
    def F(self) -> _FloatArray:
        """(8, 8)."""
    @property
    def G(self) -> _FloatArray:
        """(8, 2)."""
    @property
    def Qd(self) -> _FloatArray:
        """(8, 8)."""
    @property
    def Rd(self) -> _FloatArray:
        """(2, 2)."""
    @property
    def Nd(self) -> _FloatArray:
        """(8, 2)."""
    @property
    def P(self) -> _FloatArray:
        """DARE solution (8, 8)."""
    @property
    def h(self) -> float:
        """Sample time [s]."""
    @property
    def iterations(self) -> int: ...
    @property
    def spectral_radius(self) -> float:
        """Of F - G K_lqr (< 1)."""
    @property
    def dare_residual(self) -> float: ...
    @property
    def closed_loop_eigenvalues(self) -> npt.NDArray[np.complex128]:
        """Eigenvalues of F - G K_lqr (8,)."""

def design(
    params: Params,
    phi: Optional[float] = None,
    alpha: Optional[float] = None,
    *,
    equilibrium: Optional[Equilibrium] = None,
    h: float = 0.01,
    variant: _Variant = "consistent",
    state_excursions: Optional[_ArrayLike] = None,
    input_excursions: Optional[_ArrayLike] = None,
    r_scale: float = 1.0,
    method: _Method = "doubling",
    tol: float = 1e-12,
    max_iterations: int = 200000,
) -> Design:
    """linearize, augment, c2d, dlqr at (phi, alpha) or equilibrium=. Releases the GIL."""

@final
class GainSchedule:
    """Gains at evenly spaced phi* along a climb (section III-F)."""

    @property
    def phi(self) -> _FloatArray:
        """Scheduled phi* (n,), ascending."""
    @property
    def K(self) -> _FloatArray:
        """Paper-convention gains (n, 2, 8), in the order of phi."""
    @property
    def designs(self) -> List[Design]:
        """The designs in path order."""
    @property
    def alpha(self) -> float: ...
    @property
    def w_range(self) -> Tuple[float, float]: ...
    def gain_at(self, phi: float) -> _FloatArray:
        """K (2, 8) interpolated at reference phi*."""
    def __len__(self) -> int: ...

def schedule(
    params: Params,
    alpha: float,
    *,
    w_start: float = 0.0,
    w_end: Optional[float] = None,
    points: int = 5,
    norm: Literal["constant", "none"] = "none",
    target: Optional[float] = None,
    checks: int = 101,
    h: float = 0.01,
    variant: _Variant = "consistent",
    state_excursions: Optional[_ArrayLike] = None,
    input_excursions: Optional[_ArrayLike] = None,
    r_scale: float = 1.0,
    method: _Method = "doubling",
    tol: float = 1e-12,
    max_iterations: int = 200000,
) -> GainSchedule:
    """The gain schedule of a climb at alpha* (2 to 12 points). ``norm="none"`` (default, the
    scenarios' rule) keeps the Bryson weights; ``"constant"`` is the paper's constant-norm rule.
    Releases the GIL."""

def climb_reference(
    params: Params, alpha: float, t: _ArrayLike, duration: float, *, w_start: float = 0.0, w_end: Optional[float] = None
) -> Tuple[_FloatArray, _FloatArray]:
    """(x* (n, 6), u* (n, 2)) of a traverse lasting `duration` [s] at times t (n,)."""

def climb_phi_range(
    params: Params, alpha: float, *, w_start: float = 0.0, w_end: Optional[float] = None
) -> Tuple[float, float]:
    """(phi_S, phi_F) of a climb [rad]."""

# --- friction compensator (eq 20) ----------------------------------------------------------------

@final
class FrictionCompensator:
    """u_F = (sat(u1 a_S / b_S, a_S) / sin(alpha), sat(u2 a_T / b_T, a_T)). Raises ConfigError
    for a < 0, b <= 0 or a non-finite value."""

    def __new__(cls, a_S: float = 0.06, b_S: float = 0.04, a_T: float = 0.0, b_T: float = 0.04) -> Self: ...
    @staticmethod
    def paper() -> "FrictionCompensator": ...
    @staticmethod
    def off() -> "FrictionCompensator": ...
    @staticmethod
    def paper_bounds(params: Params) -> Tuple[float, float]:
        """(mu_k m g r / sigma_S, c_T / sigma_T), the upper bounds on (a_S, a_T)."""
    @property
    def a_S(self) -> float: ...
    @property
    def b_S(self) -> float: ...
    @property
    def a_T(self) -> float: ...
    @property
    def b_T(self) -> float: ...
    def parameters(self) -> Dict[str, float]: ...
    def within_paper_bounds(self, params: Params) -> bool: ...
    def compensate(self, u_tilde: _ArrayLike, alpha: Union[float, _ArrayLike]) -> _FloatArray:
        """u_tilde (2,) with scalar alpha -> (2,); (n, 2) with alpha scalar or (n,) -> (n, 2)."""

# --- estimators (section IV-C) -----------------------------------------------------------

@final
class EncoderEstimator:
    """A quadrature encoder velocity estimator: feed edges, read once per control step."""

    def __new__(
        cls,
        kind: Literal["like-edge", "any-edge", "counts-per-step", "mt", "pll"] = "like-edge",
        *,
        cpr: int = 360,
        clock_hz: int = 40000000,
        levels: Optional[Tuple[bool, bool]] = None,
        pll_bandwidth: Optional[float] = None,
    ) -> Self: ...
    @property
    def kind(self) -> str: ...
    @property
    def cpr(self) -> int: ...
    @property
    def clock_hz(self) -> int: ...
    def push_edge(self, channel: Literal["A", "B"], rising: bool, tick: int) -> None:
        """Raises EdgeError if the edge is rejected."""
    def push_edges(self, channel: _ArrayLike, rising: _ArrayLike, tick: _ArrayLike) -> int:
        """channel 0 = A, 1 = B; returns the number rejected."""
    def update(self, now: int) -> Dict[str, Any]:
        """{"counts", "angle" [rad], "velocity" [rad/s], "edges", "faults", "fault_names"}."""
    def run(self, channel: _ArrayLike, rising: _ArrayLike, tick: _ArrayLike, update_ticks: _ArrayLike) -> Dict[str, np.ndarray]:
        """Arrays counts, angle, velocity, edges, faults, one per update tick. Releases the GIL."""

def generate_edges(
    t: _ArrayLike,
    angle: _ArrayLike,
    *,
    cpr: int = 360,
    clock_hz: int = 40000000,
    duty_a: float = 0.5,
    duty_b: float = 0.5,
    phase_b_deg: float = 90.0,
) -> Dict[str, Any]:
    """Edges of an encoder following (t [s], angle [rad]): {"channel" (uint8), "rising" (bool),
    "tick" (uint64), "levels" (A, B) at t[0]}."""

def encoder_fault_names() -> List[str]: ...

@final
class ComplementaryFilter:
    def __new__(cls, crossover: float = 0.5, h: float = 0.01, bias_gain: float = 0.0) -> Self: ...
    @property
    def mu_ghp(self) -> float: ...
    @property
    def mu_alp(self) -> float: ...
    @property
    def theta(self) -> float: ...
    @property
    def bias(self) -> float: ...
    def update(self, gyro: float, accel_angle: float) -> float: ...
    def run(self, gyro: _ArrayLike, accel_angle: _ArrayLike) -> _FloatArray: ...

@final
class LowPass:
    def __new__(cls, cutoff: float, h: float) -> Self: ...
    @property
    def mu(self) -> float: ...
    @property
    def output(self) -> float: ...
    def update(self, x: float) -> float: ...
    def run(self, x: _ArrayLike) -> _FloatArray: ...

@final
class InertialEstimator:
    def __new__(
        cls,
        *,
        h: Optional[float] = None,
        gyro_cutoff: Optional[float] = None,
        crossover: Optional[float] = None,
        bias_gain: Optional[float] = None,
        gyro_range: Optional[float] = None,
        accel_range: Optional[float] = None,
        accel_min_norm: Optional[float] = None,
    ) -> Self: ...
    def update(self, gyro: float, accel_x: float, accel_y: float) -> Tuple[float, float, int]: ...
    def run(self, gyro: _ArrayLike, accel_x: _ArrayLike, accel_y: _ArrayLike) -> Dict[str, np.ndarray]: ...
    @staticmethod
    def fault_names() -> List[str]: ...

MODE_NAMES: List[str]
"""Contact-mode names in code order: ``simulate(...)["mode"] == 3`` means "TC"."""

def _summarize(
    scenario: Literal["balance", "traverse", "climb", "descend"],
    params: Optional[Params] = None,
    settings: Optional[Dict[str, Any]] = None,
) -> Dict[str, Any]:
    """One sweep point run here: its summary dict ("completed", "end", "t_end",
    "rms_tread_error", "rms_tread_rate", "rms_u1", "peak_u1", "peak_u2", "switches",
    "energy_residual", "steps", "rhs_evals"). ValueError/TypeError for bad settings."""

def _sweep_rayon(
    points: List[Tuple[str, Optional[Params], Optional[Dict[str, Any]]]], threads: Optional[int] = None
) -> List[Union[Dict[str, Any], str]]:
    """Many sweep points on sb-sim's rayon pool (the GIL released): per point its summary dict,
    or the error message of a point whose settings are invalid."""

@overload
def simulate(
    scenario: Literal["stairs"],
    *,
    params: Optional[Params] = None,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    keep_in_memory: bool = True,
    steps: int = ...,
    rise: float = ...,
    run: float = ...,
    approach: float = ...,
    climb: float = ...,
    arc: float = ...,
    ideal_sensors: bool = ...,
    seed: int = ...,
    normal_force: Literal["static", "paper"] = ...,
) -> Dict[str, Any]:
    """The staircase (issue 16, ``switchblade stairs``): one step on the floating base, from
    ``approach`` m (0.02) short of the touch perched on the idler, through the approach, the
    floor -> edge transfer, the planned climb, the arc and the top law, to the top face's
    perch; ``steps`` (1 to 20) steps one after the other, the stair repeating. The robot's
    tread friction takes the static normal force unless ``normal_force="paper"`` (at the
    touch's 162 deg the paper's m g / sin alpha is ten times it). Returns {"t", "q", "qd",
    "x_hat", "x_ref", "u", "end", "completed" (every step done), "completed_steps",
    "progress" (the last step's sequence), "phase_names", "entered" and "hand_overs" (the
    first step's: each phase's entry [s] or None), "steps" (each step begun: {"start",
    "entered", "progress", "hand_overs", "on_the_face", "relands"}), "peak_u", "plan" {"w", "alpha",
    "worst_margin"}, "log"}.
    ValueError for a stair the planner refuses (before the run) or bad settings, TypeError for
    unknown settings or wrong types."""

@overload
def simulate(
    scenario: Literal["balance", "traverse", "climb", "descend"],
    *,
    params: Optional[Params] = None,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    keep_in_memory: bool = True,
    duration: float = ...,
    move_time: float = ...,
    alpha: float = ...,
    alpha_deg: float = ...,
    w_start: float = ...,
    w_end: float = ...,
    rise: Optional[float] = ...,
    pitch0: float = ...,
    start_stuck: bool = ...,
    calibrate_chassis: bool = ...,
    a_S: float = ...,
    b_S: float = ...,
    a_T: float = ...,
    b_T: float = ...,
    compensator: bool = ...,
    phi_gain_scale: float = ...,
    constant_gain_norm: bool = ...,
    ideal_sensors: bool = ...,
    floating_base: bool = ...,
    mu_edge: float = ...,
    estimator: Literal["kalman", "paper", "like-edge", "any-edge", "counts-per-step", "mt", "pll"] = ...,
    velocity_estimator: Literal["like-edge", "any-edge", "counts-per-step", "mt", "pll"] = ...,
    plant_params: Optional[Union[Dict[str, float], Params]] = ...,
    plan: Optional[Dict[str, Any]] = ...,
    encoder_errors: bool = ...,
    edge_timing: Literal["sampled", "exact"] = ...,
    seed: int = ...,
    rtol: float = ...,
    atol: float = ...,
) -> Dict[str, Any]:
    """Runs a scenario of sb-sim (the GIL released) and returns its recording: arrays "t", "q",
    "qd", "mode", "x_hat", "x_ref", "u", "u_feedback", "u_friction", "u_ref", "fault", "energy",
    (modelled sensors) "stuck", "friction_hat", "watchdog", "observer_radius",
    and "events", "end", "completed", "held" (completed and near the reference at the end),
    "table2", "peak_u", "mode_time", "switches",
    "energy_residual", "work", "impact_loss", "margins", "steps", "rhs_evals", "summary", "log",
    "edge_load" (with ``floating_base=True``, the floating-base plant held on the edge, issue 16:
    {"min_normal_force" [N], "max_friction_ratio"}; else None).
    ``out`` is written while the run goes (a killed run leaves every finished chunk);
    ``keep_in_memory=False`` (needs ``out``) keeps only the final instant in the arrays, for
    runs too long for memory; a kept run above ~7 simulated hours is refused (ValueError).
    ValueError for bad settings, TypeError for unknown settings or wrong types."""

# --- the climbing planner (issue 14) ----------------------------------------------------------

def plan(
    params: Optional[Params] = None,
    rise: float = 0.178,
    run: float = 0.279,
    *,
    tilt_reserve: float = 0.05,
    max_chassis_angle_deg: float = 80.0,
    max_slope: float = 2.0,
    end_clearance: float = 0.02,
    end_alpha_min_deg: float = 0.0,
    alpha_steps: int = 161,
    w_steps: int = 45,
    edge_friction: Optional[float] = None,
    start_alpha_deg: Optional[float] = None,
) -> Dict[str, Any]:
    """The climb of a stair (rise, run [m]) planned on the equilibrium manifold: the path of
    largest worst torque margin, by dynamic programming. Returns "feasible", "worst_margin",
    "worst_w", "worst_alpha", "binding", "budget" (feedforward, friction, reserve),
    "mean_margin", "w", "alpha" (the knots), "rise", "run", "settings" (the planner settings);
    ``simulate("climb", plan=...)`` flies it, and makes it again for a robot the perch
    calibration measures to differ from its model. ``edge_friction`` (the treads' Coulomb
    coefficient on the edge) keeps alpha* where they can perch, |alpha* - 90 deg| <= atan(mu);
    ``end_alpha_min_deg`` holds the climb's end to alpha* >= it (the step onto the top face);
    ``start_alpha_deg`` starts it on the grid's row nearest it (the floor -> edge transfer's
    touch). PlanError for an impossible stair, bad settings or no path."""

def decode_telemetry(
    capture: Union[str, "os.PathLike[str]"],
    out: Union[str, "os.PathLike[str]"],
    *,
    clock_hz: float = 40e6,
) -> Dict[str, int]:
    """Decodes a firmware telemetry capture (144-byte frames, CRC-32 checked; damaged frames and
    garbage skipped) into an MCAP log at ``out`` with the simulator's channels; returns
    {"frames", "skipped_bytes", "rejected_frames", "gaps", "messages"}. ValueError for an
    unreadable capture, an unwritable log or a non-positive ``clock_hz``."""

def transfer(
    params: Optional[Params] = None,
    *,
    alpha_deg: float = 164.0,
    rise: float = 0.178,
    run: float = 0.279,
    swing: float = 3.0,
    unload: float = 1.0,
    lift: float = 0.02,
    duration: Optional[float] = None,
    mu_edge: float = 1e6,
    ideal_sensors: bool = False,
    seed: int = 1,
    climb: Optional[float] = None,
    approach: Optional[float] = None,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Dict[str, Any]:
    """The floor -> edge transfer on the floating base (issue 16, ``switchblade transfer``):
    from standing on the idler with the tread run against the edge (the climb start's
    two-contact pose at ``alpha_deg``), the chassis swings over the edge, u1 ramps until the
    tread-shaft encoder sees the belt move, and the edge controller lifts the perch ``lift`` m up
    the edge; with ``climb`` (s), after 1 s there, on up a path to the main job's alpha* and the
    tread's end in that time (``duration`` defaults to 14 s, or the whole run and 3 s with
    ``climb``); with ``approach`` (m; with the modelled sensors 29 of seeds 1-50 hold from
    0.03) it starts that far back,
    perched on the idler, and drives to the touch at 1 cm/s first. Returns {"t", "q" (N, 4),
    "qd", "x_hat" (N, 6), "x_ref", "u" (N, 2), "end", "approach_handed_at",
    "completed", "held", "phase", "stair_changes", "edge_min_normal_force",
    "idler_max_friction_ratio", "pose" {"w", "alpha", "theta_floor", "theta_edge"},
    "energy_residual", "log"}. ValueError for bad settings, a stair the robot cannot span, or
    no perch at ``alpha_deg``."""

# --- identification (sb-ident) ----------------------------------------------------------------

def excite(
    out: Union[str, "os.PathLike[str]"],
    *,
    params: Optional[Params] = None,
    supported_duration: float = 6.0,
    edge_duration: float = 10.0,
    ideal_sensors: bool = False,
    seed: int = 1,
) -> Dict[str, Any]:
    """Records the identification runs (fixture, then edge, multisine commands) into an MCAP log
    at ``out``; returns {"messages", "supported", "edge"}. ValueError for bad durations or a
    run that fell."""

def identify(
    logs: List[Union[str, "os.PathLike[str]"]],
    *,
    params: Optional[Params] = None,
    source: Literal["estimate", "state"] = "estimate",
) -> Dict[str, Any]:
    """The eleven unknowns of Table I identified from MCAP logs, given the measured masses and
    lengths in ``params``: {"params", "unbounded", "two_sigma", "at_bound",
    "condition_number", "rows", "file"}. ValueError for unreadable logs or too little
    excitation."""

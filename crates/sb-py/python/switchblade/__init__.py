"""switchblade: the Switchblade stair-climbing robot (Morozovsky & Bewley, *Stair Climbing via
Successive Perching*) from Python.

Everything numerical runs in Rust (``switchblade._core``, built from ``crates/sb-py``); this
package re-exports it and adds the paper's figures (``python -m switchblade.figures``).

Conventions
-----------
- Arrays are float64 numpy arrays, in and out; anything ``numpy.asarray`` converts is accepted.
- q = (w, phi, alpha, theta) [m, rad, rad, rad]; reduced state x = (phi, alpha, theta, phid,
  alphad, thetad); augmented x_bar = (x - x*, xi_1, xi_2); commands u in [-1, 1]^2.
- ``dlqr`` follows python-control (u = -K x); ``Design.K`` is the paper's (u_tilde = K x_bar).
- ``dlqe`` follows python-control too: (L, P, E), the predictor gain, a-priori covariance and
  estimator poles.
- A wrong shape or type raises ``TypeError``; a bad value raises ``ValueError`` (the subclasses
  ``ParamError``, ``EquilibriumError``, ``DesignError``, ``ConfigError``, ``EdgeError``, ``PlanError`` carry the
  Rust message unchanged).
- Long computations release the GIL, so sweeps can run from a thread pool.
"""

from switchblade import _core
from switchblade._core import (
    MODE_NAMES,
    ConfigError,
    ComplementaryFilter,
    Design,
    DesignError,
    EdgeError,
    EncoderEstimator,
    Equilibrium,
    EquilibriumError,
    FrictionCompensator,
    GainSchedule,
    InertialEstimator,
    LowPass,
    ParamError,
    Params,
    PlanError,
    applied_force,
    augment,
    bias_vector,
    bryson_weights,
    c2d,
    climb_phi_range,
    climb_reference,
    com_offset,
    dare,
    decode_telemetry,
    design,
    dlqe,
    dlqr,
    encoder_fault_names,
    equilibrium,
    equilibrium_at_w,
    excite,
    feasible_w_range,
    friction_force,
    full_state,
    generate_edges,
    horizontal_equilibrium,
    identify,
    impact,
    input_matrix,
    integral_output,
    kinetic_energy,
    linearize,
    mass_matrix,
    motor_torque,
    plan,
    no_slip_residual,
    null_space_basis,
    pose,
    potential_energy,
    projected_dynamics,
    reduced_dynamics,
    schedule,
    simulate,
    sin_theta_star,
    transfer,
    tread_position,
)
from switchblade.log import read_log
from switchblade.sweep import sweep

__version__: str = _core.__version__

MODES = ("NS", "T", "C", "TC")
"""The contact modes of section II, by the paper's names."""

__all__ = [
    "MODES",
    "MODE_NAMES",
    "ComplementaryFilter",
    "ConfigError",
    "Design",
    "DesignError",
    "EdgeError",
    "EncoderEstimator",
    "Equilibrium",
    "EquilibriumError",
    "FrictionCompensator",
    "GainSchedule",
    "InertialEstimator",
    "LowPass",
    "ParamError",
    "Params",
    "PlanError",
    "applied_force",
    "augment",
    "bias_vector",
    "bryson_weights",
    "c2d",
    "climb_phi_range",
    "climb_reference",
    "com_offset",
    "decode_telemetry",
    "design",
    "dare",
    "dlqe",
    "dlqr",
    "encoder_fault_names",
    "equilibrium",
    "equilibrium_at_w",
    "excite",
    "feasible_w_range",
    "friction_force",
    "full_state",
    "generate_edges",
    "horizontal_equilibrium",
    "identify",
    "impact",
    "input_matrix",
    "integral_output",
    "kinetic_energy",
    "linearize",
    "mass_matrix",
    "motor_torque",
    "plan",
    "no_slip_residual",
    "null_space_basis",
    "pose",
    "potential_energy",
    "projected_accelerations",
    "projected_dynamics",
    "reduced_dynamics",
    "read_log",
    "sweep",
    "schedule",
    "simulate",
    "transfer",
    "sin_theta_star",
    "tread_position",
]


def projected_accelerations(params, q, qd, u, law="coulomb", width=0.01):
    """q_dd (4,) in every contact mode (eq 12): a dict {"NS": ..., "T": ..., "C": ..., "TC": ...}."""
    return {mode: projected_dynamics(params, mode, q, qd, u, law, width)["qdd"] for mode in MODES}

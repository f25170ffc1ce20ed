"""Modal analysis of the two-axle vehicles: the modal stiffness of bounce, pitch, roll and warp, the natural modes
and the orifices' equivalent modal damping (beyond the thesis, which models one axle).

**Modal patterns** (:data:`PATTERNS`): the strut compressions at the corners (fl, fr, rl, rr) per unit of each
mode's coordinate, the signs of ``derive/full_vehicle.py`` (compression positive in bump; roll right side up; pitch
nose down): bounce ``(1, 1, 1, 1)`` per metre of body bounce (down), roll ``(L_s, -L_s, L_s, -L_s)`` per radian,
pitch ``(l_f, l_f, -l_r, -l_r)`` per radian, warp ``(1, -1, -1, 1)`` per metre (the front-left and rear-right
corners against the other diagonal). Bounce and warp are in N/m at the struts, roll and pitch in N m/rad. For a
vehicle whose axles are alike and whose cg is mid-wheelbase the four patterns are orthogonal.

**Modal stiffness** (:func:`modal_stiffness`):

* ``suspension``: ``psi^T K psi`` of the corner stiffness matrix ``K`` (per corner: the circuit's quasi-static
  stiffness at rest, generated ``stiffness_<key>``, times the struts per corner, with each axle's anti-roll bar
  ``K_e / (2 L_s)^2 [[1, -1], [-1, 1]]`` on its two corners); ``coupling`` is the whole matrix ``Psi^T K Psi``
  (its off-diagonal terms couple the modes);
* ``with_tyres``: bounce, roll and pitch of the body with the road fixed and the axles free (the axles condensed
  out of the vehicle's stiffness matrix: struts in series with the tyres); warp as the tyres' load change per unit
  twist of the road under them, ``(1, -1, -1, 1)`` at the tyres, with the body and axles free (the twist-ditch
  stiffness). Neither holds the gravity terms, which the natural modes do.

**Natural modes** (:func:`natural_modes`): the linearisation at rest (:func:`hpmodel.analysis.linearise`), each
mode named by the group of coordinates that holds most of its kinetic energy (:data:`GROUPS`: body bounce, pitch,
roll; wheel hop of an axle's bounce; the axles' rolls together, ``axle roll``, and against each other,
``warp``). At rest the turbulent orifices have no slope: their damping shows in :func:`equivalent_damping`.

**Equivalent modal damping** (:func:`equivalent_damping`): at a stated strut velocity amplitude ``V`` (the largest
corner's), the viscous coefficient that dissipates per cycle what the circuit's damping forces do along the
pattern, ``c = (1 / (pi Q)) int_0^2pi psi . F_d(psi Q cos tau) cos tau dtau``, ``Q = V / max|psi|``, ``F_d`` the
corner forces at zero stroke (Gauss-Legendre in ``tau``); the damping ratio ``c / (2 sqrt(K M))`` with the
with-tyres stiffness and the body's mass or inertia (warp: the axles' roll inertias against the struts and
tyres, ``(I_uf + I_ur) / L_s^2`` and ``K_warp + 4 K_t (L_t / L_s)^2`` per corner count). Circuits whose flows
need states of their own (oil that can go more than one way) have no force-velocity law at a stroke: refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from hpmodel import analysis, configs
from hpmodel import model as hm
from hpmodel.circuit import Circuit
from hpmodel.params import Parameters
from hpmodel.vehicle import VehicleError, VehicleSystem, axle_values

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "compare",
    "corner_stiffness",
    "equivalent_damping",
    "figure",
    "GROUPS",
    "ModalStiffness",
    "modal_stiffness",
    "MODES",
    "natural_modes",
    "PATTERNS",
    "patterns",
    "table",
    "UNITS",
    "VELOCITY_AMPLITUDE",
]

#: the four modes of the suspension, in order
MODES = ("bounce", "pitch", "roll", "warp")
#: their units
UNITS = {"bounce": "N/m", "pitch": "N m/rad", "roll": "N m/rad", "warp": "N/m"}
#: the modal patterns at the corners (fl, fr, rl, rr) in words (module docstring)
PATTERNS = {
    "bounce": "(1, 1, 1, 1): every corner alike",
    "pitch": "(l_f, l_f, -l_r, -l_r): front against rear",
    "roll": "(L_s, -L_s, L_s, -L_s): left against right",
    "warp": "(1, -1, -1, 1): one diagonal against the other",
}
#: the coordinate groups that name a natural mode, by their share of its kinetic energy
GROUPS = ("bounce", "pitch", "roll", "wheel hop (front)", "wheel hop (rear)", "axle roll", "warp")
#: the default strut velocity amplitude of the equivalent damping [m/s]
VELOCITY_AMPLITUDE = 0.1
#: Gauss-Legendre points over a cycle
_CYCLE_POINTS = 64


def _velocity(velocity: float) -> None:
    """Refuse a strut velocity amplitude outside (0, 10] m/s (NaN included)."""
    if not (isinstance(velocity, (int, float)) and math.isfinite(velocity) and 0 < velocity <= 10):
        raise VehicleError(f"velocity amplitude {velocity!r} m/s is out of range: valid range is (0, 10] m/s")


def _two_axles(system: VehicleSystem) -> None:
    if not system.mechanics.two_axles:
        raise VehicleError(
            f"modal analysis is of the two-axle vehicles (--vehicle full or pitch-plane); {system.config.name} "
            f"is a {system.config.plane}-plane circuit"
        )
    if system.compressible:
        raise VehicleError("modal analysis takes incompressible struts (their quasi-static stiffness at rest)")


def patterns(system: VehicleSystem) -> np.ndarray:
    """The modal patterns (:data:`MODES` by corners fl, fr, rl, rr) of ``system``'s geometry."""
    vals = axle_values(system.config, system.params, system.model, system.assumptions)
    L, lf, lr = vals["L_s"], vals["l_f"], vals["l_r"]
    return np.array([[1, 1, 1, 1], [lf, lf, -lr, -lr], [L, -L, L, -L], [1, -1, -1, 1]], float)


def corner_stiffness(system: VehicleSystem) -> np.ndarray:
    """The corner stiffness matrix [N/m] of the suspension at rest (module docstring): the circuit's per strut times
    the struts per corner, with the axles' anti-roll bars."""
    _two_axles(system)
    name = f"stiffness_{system.config.key}"
    vals = system.suspension.values
    K = hm.evaluate("derived", name, p=hm.vector("derived", name, "p", vals))["K"].reshape(4, 4)
    av = axle_values(system.config, system.params, system.model, system.assumptions)
    K = system.strut_count * K
    L = av["L_s"]
    for i, axle in ((0, "f"), (2, "r")):
        bar = av[f"K_e{axle}"] / (2 * L) ** 2
        K[i : i + 2, i : i + 2] += bar * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return K


def _stiffness_matrix(system: VehicleSystem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The full vehicle's stiffness matrix in its coordinates (struts and bars through the corner matrix, the
    tyres), the tyres' Jacobian and their stiffnesses: without gravity terms (module docstring)."""
    e = system.expressions
    q = e["X"][: len(system.mechanics.coordinates)]
    x = ca.vertcat(*[e["outputs"][f"x_{c}"] for c in system.mechanics.corners])
    road = e["excitation"]["road"]
    tyre = ca.vertcat(*[e["outputs"][f"F_t{c}"] for c in system.mechanics.corners])
    f = ca.Function(
        "jacobians",
        [e["X"], e["Z"], road, e["P"]],
        [ca.jacobian(x, q), ca.jacobian(tyre, road[:4]), ca.jacobian(tyre, q)],
    )
    at = (system.equilibrium, np.zeros(len(system.algebraic)), np.zeros(road.numel()), system.free_values)
    Jx, slope, tyre_q = (np.array(m.full()) for m in f(*at))
    Kt_diag = np.diag(slope)  # each tyre's stiffness: its force's slope in its own road input
    Jt = -tyre_q / Kt_diag[:, None]  # the contact points' displacement per coordinate
    K = Jx.T @ corner_stiffness(system) @ Jx + Jt.T @ np.diag(Kt_diag) @ Jt
    return K, Jt, Kt_diag


@dataclass(frozen=True)
class ModalStiffness:
    """:func:`modal_stiffness`'s answer: per mode of :data:`MODES`, the suspension's and with the tyres; the
    coupling matrix of the suspension; the patterns."""

    suspension: dict
    with_tyres: dict
    coupling: np.ndarray
    patterns: np.ndarray


def modal_stiffness(system: VehicleSystem) -> ModalStiffness:
    """The modal stiffness of bounce, pitch, roll and warp of ``system`` (module docstring)."""
    psi = patterns(system)
    Kc = corner_stiffness(system)
    coupling = psi @ Kc @ psi.T
    suspension = dict(zip(MODES, np.diag(coupling).tolist()))
    with_tyres = {}
    if system.vehicle == "full":
        K, Jt, kt = _stiffness_matrix(system)
        body, axles = [0, 1, 2], [3, 4, 5, 6]
        condensed = K[np.ix_(body, body)] - K[np.ix_(body, axles)] @ np.linalg.solve(
            K[np.ix_(axles, axles)], K[np.ix_(axles, body)]
        )
        with_tyres = {"bounce": condensed[0, 0], "roll": condensed[1, 1], "pitch": condensed[2, 2]}
        ground = np.diag(kt) - np.diag(kt) @ Jt @ np.linalg.solve(K, Jt.T @ np.diag(kt))
        warp = np.array([1.0, -1.0, -1.0, 1.0])
        with_tyres["warp"] = float(warp @ ground @ warp)
        with_tyres = {m: float(with_tyres[m]) for m in MODES}
    scale = max(abs(v) for v in suspension.values())
    clean = lambda d: {m: 0.0 if abs(v) < 1e-9 * scale else v for m, v in d.items()}  # rounding's residue of 0
    return ModalStiffness(clean(suspension), clean(with_tyres), coupling, psi)


def _group_shares(system: VehicleSystem, shape: np.ndarray) -> dict:
    """Each :data:`GROUPS` entry's share of a mode's kinetic energy (its coordinates' part ``shape``)."""
    vals = axle_values(system.config, system.params, system.model, system.assumptions)
    names = system.mechanics.coordinates
    mass = {
        "x_s": vals["m_s"],
        "theta_s": vals["I_s"],
        "phi_s": vals["I_p"],
        "x_uf": vals["m_uf"],
        "theta_uf": vals["I_uf"],
        "x_ur": vals["m_ur"],
        "theta_ur": vals["I_ur"],
    }
    amp = dict(zip(names, shape))
    energy = {k: mass[k] * abs(amp.get(k, 0.0)) ** 2 for k in mass}
    # the axles' rolls as together and against each other (in their inertia-weighted form)
    a, b = (
        math.sqrt(mass["theta_uf"]) * amp.get("theta_uf", 0.0),
        math.sqrt(mass["theta_ur"]) * amp.get("theta_ur", 0.0),
    )
    shares = {
        "bounce": energy["x_s"],
        "pitch": energy["phi_s"],
        "roll": energy["theta_s"],
        "wheel hop (front)": energy["x_uf"],
        "wheel hop (rear)": energy["x_ur"],
        "axle roll": abs(a + b) ** 2 / 2,
        "warp": abs(a - b) ** 2 / 2,
    }
    total = sum(shares.values()) or 1.0
    return {k: v / total for k, v in shares.items()}


def natural_modes(system: VehicleSystem, lateral: float = 0.0, longitudinal: float = 0.0) -> list[dict]:
    """The natural modes at rest, or about the static state under a steady ``lateral`` and ``longitudinal``
    acceleration [m/s^2] (the rolled and pitched body, :func:`hpmodel.analysis.static_state`; its gas springs no
    longer symmetric), by frequency (module docstring): ``mode`` (the group of :data:`GROUPS` with the largest
    share), ``frequency_hz``, ``damped_frequency_hz``, ``damping_ratio``, ``participation`` (the groups' shares of its
    kinetic energy)."""
    _two_axles(system)
    if lateral or longitudinal:
        state = analysis.static_state(system, lateral=lateral, longitudinal=longitudinal)
        lin = analysis.linearise(system, tuple(state), analysis.steady_inputs(system, 0.0, lateral, longitudinal))
    else:
        lin = analysis.linearise(system)
    n = len(system.mechanics.coordinates)
    eig, vec = np.linalg.eig(lin.A)
    rows = []
    for lam, shape in zip(eig, vec.T):
        if lam.imag <= 1e-9 or abs(lam) == 0:
            continue
        share = _group_shares(system, shape[:n])
        rows.append(
            {
                "mode": max(share, key=share.get),
                "frequency_hz": abs(lam) / (2 * math.pi),
                "damped_frequency_hz": lam.imag / (2 * math.pi),
                "damping_ratio": -lam.real / abs(lam),
                "participation": share,
            }
        )
    return sorted(rows, key=lambda r: r["frequency_hz"])


def equivalent_damping(system: VehicleSystem, velocity: float = VELOCITY_AMPLITUDE) -> list[dict]:
    """The equivalent viscous damping of the circuit along each modal pattern at the strut velocity amplitude
    ``velocity`` [m/s] (module docstring): ``damping_coefficient`` (N s/m or N m s/rad) and ``damping_ratio``."""
    _velocity(velocity)
    _two_axles(system)
    if system.suspension.states or system.algebraic:
        raise VehicleError(
            f"{system.config.name}: its flows need states of their own (oil that can go more than one way, or a "
            "valve's drop): no force-velocity law at a stroke; read its damping from a time response"
        )
    stiffness = modal_stiffness(system)
    vals = axle_values(system.config, system.params, system.model, system.assumptions)
    x, v = ca.SX.sym("x", 4), ca.SX.sym("v", 4)
    out = system.suspension.output(x, v, ca.SX(0, 1), ca.SX(0, 1))
    force = ca.Function("corner_force", [x, v], [system.strut_count * out.force])
    F0 = np.array(force(np.zeros(4), np.zeros(4)).full()).ravel()  # at rest: no damping force
    nodes, weights = np.polynomial.legendre.leggauss(_CYCLE_POINTS)
    tau = math.pi * (nodes + 1)  # over [0, 2 pi]
    masses = {
        "bounce": vals["m_s"],
        "pitch": vals["I_p"],
        "roll": vals["I_s"],
        "warp": (vals["I_uf"] + vals["I_ur"]) / vals["L_s"] ** 2,
    }
    rows = []
    for mode, psi in zip(MODES, stiffness.patterns):
        Q = velocity / np.max(np.abs(psi))
        speeds = np.outer(psi * Q, np.cos(tau))
        F = np.array(force.map(len(tau))(np.zeros((4, len(tau))), speeds).full())
        work = np.sum(weights * np.cos(tau) * (psi @ (F - F0[:, None]))) * math.pi
        c = float(work / (math.pi * Q))
        if mode == "warp":
            k = stiffness.suspension["warp"] + 4 * vals["K_tf"] * (vals["L_t"] / vals["L_s"]) ** 2
        else:
            k = stiffness.with_tyres.get(mode, stiffness.suspension[mode])  # the pitch plane: the suspension's
        rows.append(
            {
                "mode": mode,
                "velocity_amplitude_m_per_s": float(velocity),
                "damping_coefficient": c,
                "unit": "N s/m" if UNITS[mode] == "N/m" else "N m s/rad",
                "damping_ratio": c / (2 * math.sqrt(k * masses[mode])) if k > 0 else None,
            }
        )
    return rows


def compare(
    circuits: list[Circuit] | None = None, params: Parameters = Parameters(), velocity: float = VELOCITY_AMPLITUDE
) -> list[dict]:
    """One row per four-wheel circuit (default: every four-wheel preset) and mode: its modal stiffness (suspension
    and with the tyres) and, where the circuit has a force-velocity law, its equivalent damping ratio."""
    from hpmodel import circuit as hc

    _velocity(velocity)
    circuits = circuits or [configs.get(n) for n in hc.presets() if hc.preset(n).plane == "full"]
    rows = []
    for c in circuits:
        system = VehicleSystem(c, params, vehicle="full")
        k = modal_stiffness(system)
        try:
            damping = {r["mode"]: r["damping_ratio"] for r in equivalent_damping(system, velocity)}
        except VehicleError:
            damping = {}
        for mode in MODES:
            rows.append(
                {
                    "circuit": c.name,
                    "mode": mode,
                    "unit": UNITS[mode],
                    "modal_stiffness": k.suspension[mode],
                    "with_tyres": k.with_tyres[mode],
                    "damping_ratio": damping.get(mode),
                }
            )
    return rows


def table(
    system: VehicleSystem, velocity: float = VELOCITY_AMPLITUDE, lateral: float = 0.0, longitudinal: float = 0.0
) -> list[dict]:
    """The rows of ``hpmodel modes --circuit``: one per mode of :data:`MODES` (its modal stiffness, suspension and
    with the tyres; the natural mode of that name, its frequency, damping ratio and participation, at rest or about
    the steady ``lateral`` and ``longitudinal`` acceleration's state, :func:`natural_modes`; the equivalent damping
    ratio at ``velocity``), then one per other natural mode (wheel hop, axle roll)."""
    _velocity(velocity)  # refused here: a circuit without a force-velocity law only goes without its damping
    stiffness = modal_stiffness(system)
    natural = natural_modes(system, lateral, longitudinal)
    try:
        damping = {r["mode"]: r["damping_ratio"] for r in equivalent_damping(system, velocity)}
    except VehicleError:
        damping = {}
    rows = []
    for mode in MODES:
        own = [r for r in natural if r["mode"] == mode]
        first = own[0] if own else None
        rows.append(
            {
                "mode": mode,
                "unit": UNITS[mode],
                "modal_stiffness": stiffness.suspension[mode],
                "with_tyres": stiffness.with_tyres.get(mode),
                "frequency_hz": first["frequency_hz"] if first else None,
                "damping_ratio": first["damping_ratio"] if first else None,
                "equivalent_damping_ratio": damping.get(mode),
                "participation": first["participation"][mode] if first else None,
            }
        )
    for r in natural:
        if r["mode"] not in MODES:
            rows.append(
                {
                    "mode": r["mode"],
                    "unit": None,
                    "modal_stiffness": None,
                    "with_tyres": None,
                    "frequency_hz": r["frequency_hz"],
                    "damping_ratio": r["damping_ratio"],
                    "equivalent_damping_ratio": None,
                    "participation": r["participation"][r["mode"]],
                }
            )
    return rows


def figure(rows: list[dict]) -> Figure:
    """A bar chart of :func:`compare`'s rows: the four modal stiffnesses of the suspension per circuit, each mode in
    a panel of its own unit, with the tyres hatched beside."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    circuits = list(dict.fromkeys(r["circuit"] for r in rows))
    fig, axes = plt.subplots(1, len(MODES), figsize=(3.2 * len(MODES), 3.8), squeeze=False)
    x = np.arange(len(circuits))
    for ax, mode in zip(axes[0], MODES):
        by = {r["circuit"]: r for r in rows if r["mode"] == mode}
        scale = 1e6
        ax.bar(x - 0.2, [by[c]["modal_stiffness"] / scale for c in circuits], 0.4, label="suspension")
        ax.bar(x + 0.2, [(by[c]["with_tyres"] or 0.0) / scale for c in circuits], 0.4, hatch="//", label="with tyres")
        ax.set_xticks(x, circuits, rotation=60, ha="right", fontsize=8)
        ax.set_title(f"{mode} [M{UNITS[mode]}]", fontsize=10)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0, -1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.suptitle("Modal stiffness of the four-wheel circuits")
    fig.tight_layout()
    return fig

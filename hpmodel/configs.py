"""The thesis' configurations as circuit presets, and the symbol values of any circuit.

A configuration is not code: it is a circuit file (:mod:`hpmodel.circuit`), the thesis' five shipped as
presets in ``hpmodel/circuits``. Each names a strut type (which sets the floating piston area ``A_FP``
and so the static gas volume), its branches (the orifices in the struts, the interconnecting pipes),
the effective orifice area of section 3.3, and whether an anti-roll bar is fitted.

========  ==========  ============  ===============  =========
name      strut type  layout        orifice area     roll bar
========  ==========  ============  ===============  =========
UC        I           unconnected   0.75e-4 m^2      no
UC-RB     I           unconnected   0.75e-4 m^2      yes
IC-I      I           cross_13      58e-6 m^2        no
IC-II     II          cross_13      58e-6 m^2        no
IC-IIa    IIa         cross_23      70e-6 m^2        no
========  ==========  ============  ===============  =========

Table 3.3 evaluates the unconnected configurations with type-I struts (their
roll stiffness 520.6 kNm/rad follows from the type-I gas volume).
"""

from __future__ import annotations

from hpmodel import circuit as hc
from hpmodel.circuit import Circuit, CircuitError
from hpmodel.params import Parameters

__all__ = ["ConfigurationError", "get", "parameter_values", "PRESETS", "ROLL_BAR_REFERENCE"]

#: a configuration that cannot be had is a circuit error
ConfigurationError = CircuitError

#: the thesis' configurations, by name
PRESETS: dict[str, Circuit] = {name: hc.preset(name) for name in hc.PRESET_ORDER}


def parameter_values(config: Circuit, p: Parameters) -> dict[str, float]:
    """Values of the model symbols (``derive.symbols`` names, and the circuit's own) for ``config``.

    The static operating point (``P_40``, ``V_40``, ``V_C``) is not included:
    it follows from the design functions of each model.
    """
    area = config.effective_orifice_area(p)
    thesis = {
        "A_1": p.strut.main_piston_area,
        "A_3": p.strut.annular_area,
        "A_e": p.strut.effective_area,
        "A_FP": config.floating_piston_area(p),
        "A_12": area,
        "A_13": area,  # u_2 a_12 = u_3 a_13, as eq 2.107 assumes
        "L_s": p.vehicle.strut_half_track,
        "D": p.pipe.diameter,
        "L_p": p.pipe.length,
        "J": float(p.pipe.count),
        "rho": p.fluid.density,
        "mu": p.fluid.viscosity,
        "C_d": p.fluid.discharge_coefficient,
        "n": p.fluid.polytropic_index,
        "P_a": p.fluid.atmospheric_pressure,
        "g": p.vehicle.gravity,
        "N_u": float(p.vehicle.struts_per_side),
        "W": p.vehicle.sprung_mass * p.vehicle.gravity / (2 * p.vehicle.struts_per_side),
        "x_0": p.strut.static_deflection,
        "E": p.fluid.bulk_modulus,
        "V_2": config.chamber2_oil_volume(p),
        "x_10": p.strut.chamber1_length,
        "x_30": p.strut.chamber3_length,
        "m_f": p.strut.floating_piston_mass,
        "F_c": p.strut.seal_friction,
        "v_f": p.strut.friction_velocity,
        "p_eps": p.fluid.flow_regularisation_pressure,
        "p_v": p.fluid.vapour_pressure,
        "alpha_0": p.fluid.entrained_air,
        "n_a": p.fluid.air_polytropic_index,
        "rho_a": p.fluid.air_density,
        "eps_c": p.fluid.cavitation_smoothing,
        # cavity growth per unit of the chamber unknown: a main piston at 1 m/s per MPa
        "k_c": p.strut.main_piston_area * 1.0 / 1e6,
        "x_b": p.strut.bump_clearance,
        "x_rb": p.strut.rebound_clearance,
        "k_b": p.strut.stop_stiffness,
        "l_b": p.strut.stop_engagement,
        "c_b": p.strut.stop_damping,
        "k_f": p.strut.piston_stop_stiffness,
        "l_f": p.strut.piston_stop_engagement,
        "c_f": p.strut.piston_stop_damping,
        "f_f": p.strut.piston_stop_volume_fraction,
    }
    if config.plane == "full":  # one strut of a corner's (half a side's N_u) carries its axle's share of the weight
        per_corner = p.vehicle.struts_per_side / 2
        share = {"f": p.axles.front_share, "r": 1 - p.axles.front_share}
        thesis.update({f"W_{a}": share[a] * p.vehicle.sprung_mass * p.vehicle.gravity / (2 * per_corner) for a in "fr"})
    return {**thesis, **config.parameter_values(p)}


#: UC-RB's bar makes its static roll stiffness equal to this configuration's (Table 3.3)
ROLL_BAR_REFERENCE = "IC-II"


def get(name: str) -> Circuit:
    """The preset called ``name`` (case-insensitive) or the circuit in the file ``name``, its functions
    registered (:func:`hpmodel.model.register`)."""
    from hpmodel import model

    circuit = hc.load(name)
    model.register(circuit)
    return circuit

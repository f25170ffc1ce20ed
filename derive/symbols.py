"""Every symbol of the derivation, with its SI dimension and meaning.

This is the single place where symbols are created, so that the derived model
(:mod:`derive.struts`), the transcribed equations (:mod:`derive.published`) and
the dimensional check (:mod:`derive.dimensions`) speak about the same objects.

Sign conventions (derived model)
--------------------------------
* ``x_l, x_r``: strut compression [m] measured from static equilibrium,
  positive when the main piston moves into chamber 1 (bump).
* ``v_l, v_r``: compression velocities [m/s].
* ``theta``: suspension roll angle [rad]; pure roll is ``x_l = -L_s theta``,
  ``x_r = +L_s theta`` (eq 2.105).
* Strut force ``F_i`` [N]: force pushing the sprung mass up, minus the static
  load it carries, so ``F_i = 0`` at static equilibrium.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

#: dimension exponents (mass, length, time)
Dim = tuple


@dataclass(frozen=True)
class Quantity:
    """A symbol with its dimension and description."""

    symbol: sp.Symbol
    dim: Dim
    unit: str
    description: str


_REGISTRY: dict[sp.Symbol, Quantity] = {}


def _q(name: str, dim: Dim, unit: str, description: str, **assumptions) -> sp.Symbol:
    s = sp.Symbol(name, **(assumptions or {"positive": True}))
    _REGISTRY[s] = Quantity(s, dim, unit, description)
    return s


LENGTH = (0, 1, 0)
AREA = (0, 2, 0)
VOLUME = (0, 3, 0)
PRESSURE = (1, -1, -2)
FORCE = (1, 1, -2)
MOMENT = (1, 2, -2)
VELOCITY = (0, 1, -1)
NONE = (0, 0, 0)

# geometry (Table 3.2) ------------------------------------------------------
A_1 = _q("A_1", AREA, "m^2", "main piston area")
A_3 = _q("A_3", AREA, "m^2", "annular area (chamber 3)")
A_FP = _q("A_FP", AREA, "m^2", "floating piston area (A_e for type I, A_1 for type II/IIa)")
A_e = _q("A_e", AREA, "m^2", "effective (rod) area A_1 - A_3")
A_12 = _q("A_12", AREA, "m^2", "effective orifice area u_2 a_12 between chambers 1 and 2")
A_13 = _q("A_13", AREA, "m^2", "effective orifice area u_3 a_13 between chambers 1 and 3")
L_s = _q("L_s", LENGTH, "m", "lateral distance strut to sprung-mass cg (half strut track)")
D = _q("D", LENGTH, "m", "interconnecting pipe diameter")
L_p = _q("L_p", LENGTH, "m", "interconnecting pipe length (not stated in the thesis)")
J = _q("J", NONE, "1", "number of parallel interconnecting pipes (eq 2.112)")
Q = _q("Q", (0, 3, -1), "m^3/s", "total flow through the interconnecting pipes", real=True)

# fluid and gas (Table 3.1) ---------------------------------------------------
rho = _q("rho", (1, -3, 0), "kg/m^3", "oil mass density")
mu = _q("mu", (1, -1, -1), "Pa s", "oil dynamic viscosity")
C_d = _q("C_d", NONE, "1", "orifice discharge coefficient")
n = _q("n", NONE, "1", "polytropic index")
P_a = _q("P_a", PRESSURE, "Pa", "atmospheric pressure")
E = _q("E", PRESSURE, "Pa", "oil bulk modulus")
V_2 = _q("V_2", VOLUME, "m^3", "oil volume of chamber 2 (compressible rates)")
g = _q("g", (0, 1, -2), "m/s^2", "gravitational acceleration")
N_u = _q("N_u", NONE, "1", "number of struts on each side")

# valves (eq 3.6) --------------------------------------------------------------
G_v = _q("G_v", NONE, "1", "damping-valve area ratio: full opening over orifice area (section 3.3)")
P_cl = _q("P_cl", PRESSURE, "Pa", "pressure drop at which the valve starts to move")
P_ch = _q("P_ch", PRESSURE, "Pa", "pressure drop at which the valve reaches its end position")
eps_v = _q("eps_v", NONE, "1", "width of the smooth valve law, in units of P_ch - P_cl")
dp = _q("dp", PRESSURE, "Pa", "pressure drop across a restriction", real=True)
d_v = _q("d_v", LENGTH, "m", "minimum opening of the normally-open valve (eqs 2.113-2.114)")
D_v = _q("D_v", LENGTH, "m", "opening diameter of the normally-open valve")
K_v = _q("K_v", NONE, "1", "severity of the cosine valve law (eq 2.114)")
L_1 = _q("L_1", NONE, "1", "upstream tap distance over pipe diameter (eq 3.9)", nonnegative=True)
L_2 = _q("L_2", NONE, "1", "downstream tap distance over pipe diameter (eq 3.9)", nonnegative=True)

# roll-plane vehicle (section 2.3, Table 3.1) -----------------------------------
m_s = _q("m_s", (1, 0, 0), "kg", "sprung mass")
m_u = _q("m_u", (1, 0, 0), "kg", "unsprung mass")
I_s = _q("I_s", (1, 2, 0), "kg m^2", "sprung-mass roll moment of inertia")
I_u = _q("I_u", (1, 2, 0), "kg m^2", "unsprung-mass roll moment of inertia")
K_t = _q("K_t", (1, 0, -2), "N/m", "tyre stiffness (each side)")
C_t = _q("C_t", (1, 0, -1), "N s/m", "tyre damping (each side)", nonnegative=True)
L_t = _q("L_t", LENGTH, "m", "lateral distance tyre to unsprung-mass cg (half tyre track)")
h_2 = _q("h_2", LENGTH, "m", "height of the sprung-mass cg above the roll centre")
h_r = _q("h_r", LENGTH, "m", "height of the roll centre above the ground (roll-centre axis)")
h_u = _q("h_u", LENGTH, "m", "height of the unsprung-mass cg above the ground (roll-centre axis)")
K_e = _q("K_e", MOMENT, "N m/rad", "anti-roll bar roll stiffness (UC-RB)", nonnegative=True)
a_y = _q("a_y", (0, 1, -2), "m/s^2", "lateral acceleration", real=True)
x_s = _q("x_s", LENGTH, "m", "sprung-mass bounce (up) from static equilibrium", real=True)
x_u = _q("x_u", LENGTH, "m", "unsprung-mass bounce (up) from static equilibrium", real=True)
theta_s = _q("theta_s", NONE, "rad", "sprung-mass roll angle (right side up)", real=True)
theta_u = _q("theta_u", NONE, "rad", "unsprung-mass roll angle (right side up)", real=True)
xd_s = _q("xd_s", VELOCITY, "m/s", "sprung-mass bounce velocity", real=True)
xd_u = _q("xd_u", VELOCITY, "m/s", "unsprung-mass bounce velocity", real=True)
thetad_s = _q("thetad_s", (0, 0, -1), "rad/s", "sprung-mass roll velocity", real=True)
thetad_u = _q("thetad_u", (0, 0, -1), "rad/s", "unsprung-mass roll velocity", real=True)
x_ol = _q("x_ol", LENGTH, "m", "road input under the left tyre", real=True)
x_or = _q("x_or", LENGTH, "m", "road input under the right tyre", real=True)
xd_ol = _q("xd_ol", VELOCITY, "m/s", "road input velocity under the left tyre", real=True)
xd_or = _q("xd_or", VELOCITY, "m/s", "road input velocity under the right tyre", real=True)
xdd_s = _q("xdd_s", (0, 1, -2), "m/s^2", "sprung-mass bounce acceleration", real=True)
thetadd_s = _q("thetadd_s", (0, 0, -2), "rad/s^2", "sprung-mass roll acceleration", real=True)
xdd_u = _q("xdd_u", (0, 1, -2), "m/s^2", "unsprung-mass bounce acceleration", real=True)
thetadd_u = _q("thetadd_u", (0, 0, -2), "rad/s^2", "unsprung-mass roll acceleration", real=True)
F_l = _q("F_l", FORCE, "N", "left suspension force on the sprung mass (all struts of the side)", real=True)
F_r = _q("F_r", FORCE, "N", "right suspension force on the sprung mass (all struts of the side)", real=True)

# compressible struts (sections 2.4.3, 2.4.5, 2.4.7) ------------------------------
x_10 = _q("x_10", LENGTH, "m", "length of chamber 1 at static equilibrium (not stated)")
x_30 = _q("x_30", LENGTH, "m", "length of chamber 3 at static equilibrium (not stated)")
m_f = _q("m_f", (1, 0, 0), "kg", "floating-piston mass (not stated)")
F_c = _q("F_c", FORCE, "N", "floating-piston seal friction (eqs 2.40, 2.46)", nonnegative=True)
v_f = _q("v_f", VELOCITY, "m/s", "velocity width of the regularised seal friction")
p_eps = _q("p_eps", PRESSURE, "Pa", "pressure width of the regularised orifice law at zero drop")
P_1l = _q("P_1l", PRESSURE, "Pa", "oil pressure, chamber 1, left strut", real=True)
P_1r = _q("P_1r", PRESSURE, "Pa", "oil pressure, chamber 1, right strut", real=True)
P_2l = _q("P_2l", PRESSURE, "Pa", "oil pressure, chamber 2, left strut", real=True)
P_2r = _q("P_2r", PRESSURE, "Pa", "oil pressure, chamber 2, right strut", real=True)
P_3l = _q("P_3l", PRESSURE, "Pa", "oil pressure, chamber 3, left strut", real=True)
P_3r = _q("P_3r", PRESSURE, "Pa", "oil pressure, chamber 3, right strut", real=True)
y_l = _q("y_l", LENGTH, "m", "floating-piston travel into the gas, left strut", real=True)
y_r = _q("y_r", LENGTH, "m", "floating-piston travel into the gas, right strut", real=True)
yd_l = _q("yd_l", VELOCITY, "m/s", "floating-piston velocity, left strut", real=True)
yd_r = _q("yd_r", VELOCITY, "m/s", "floating-piston velocity, right strut", real=True)
Q_12l = _q("Q_12l", (0, 3, -1), "m^3/s", "flow from chamber 1 to 2 of the left strut (eq 2.33)", real=True)
Q_1l3r = _q("Q_1l3r", (0, 3, -1), "m^3/s", "flow from chamber 1l to 3r through the pipe (eq 2.33)", real=True)

# physical limits (beyond the thesis) -----------------------------------------------
alpha_0 = _q("alpha_0", NONE, "1", "entrained-air volume fraction of the oil at atmospheric pressure", nonnegative=True)
n_a = _q("n_a", NONE, "1", "polytropic index of the entrained air (1: isothermal)")
p_v = _q("p_v", PRESSURE, "Pa", "minimum (vapour) pressure of the oil, absolute")
rho_a = _q("rho_a", (1, -3, 0), "kg/m^3", "density of the entrained air at atmospheric pressure")
P_oil = _q("P_oil", PRESSURE, "Pa", "absolute oil pressure (argument of the fluid laws)")
eps_c = _q("eps_c", PRESSURE, "Pa", "width of the smooth cavitation law (0: exact)", nonnegative=True)
k_c = _q("k_c", (-1, 4, 1), "m^3/(s Pa)", "scale of the cavity growth rate per unit of chamber unknown")
x_b = _q("x_b", LENGTH, "m", "bump-stop clearance: strut compression at first contact")
x_rb = _q("x_rb", LENGTH, "m", "rebound-stop clearance: strut extension at first contact")
k_b = _q("k_b", (1, 0, -2), "N/m", "end-stop stiffness once fully engaged")
l_b = _q("l_b", LENGTH, "m", "end-stop engagement length over which the stiffness builds up")
c_b = _q("c_b", (1, 0, -1), "N s/m", "end-stop damping once fully engaged", nonnegative=True)
k_f = _q("k_f", (1, 0, -2), "N/m", "floating-piston stop stiffness once fully engaged", nonnegative=True)
l_f = _q("l_f", LENGTH, "m", "floating-piston stop engagement length")
c_f = _q("c_f", (1, 0, -1), "N s/m", "floating-piston stop damping once fully engaged", nonnegative=True)
f_f = _q("f_f", NONE, "1", "fraction of the chamber-2 oil volume left when the floating piston meets its stop")
W_t = _q("W_t", FORCE, "N", "static load on the tyres of one side")
w_t = _q("w_t", FORCE, "N", "force width of the smooth tyre lift-off law")
F_tl = _q("F_tl", FORCE, "N", "left tyre force on the unsprung mass, up, minus its static load", real=True)
F_tr = _q("F_tr", FORCE, "N", "right tyre force on the unsprung mass, up, minus its static load", real=True)

# static operating point ----------------------------------------------------
P_40 = _q("P_40", PRESSURE, "Pa", "absolute gas pressure at static equilibrium")
V_40 = _q("V_40", VOLUME, "m^3", "gas volume at static equilibrium")
P_C = _q("P_C", PRESSURE, "Pa", "gas charge pressure")
V_C = _q("V_C", VOLUME, "m^3", "gas charge volume")
x_0 = _q("x_0", LENGTH, "m", "static deflection")
W = _q("W", FORCE, "N", "static load carried by one strut")

# motion ----------------------------------------------------------------------
x_l = _q("x_l", LENGTH, "m", "left strut compression", real=True)
x_r = _q("x_r", LENGTH, "m", "right strut compression", real=True)
v_l = _q("v_l", VELOCITY, "m/s", "left strut compression velocity", real=True)
v_r = _q("v_r", VELOCITY, "m/s", "right strut compression velocity", real=True)
x = _q("x", LENGTH, "m", "common (vertical) strut compression", real=True)
v = _q("v", VELOCITY, "m/s", "common (vertical) strut velocity", real=True)
theta = _q("theta", NONE, "rad", "suspension roll angle", real=True)
omega = _q("omega", (0, 0, -1), "rad/s", "suspension roll velocity", real=True)
P_4 = _q("P_4", PRESSURE, "Pa", "instantaneous gas pressure")
P_4l = _q("P_4l", PRESSURE, "Pa", "gas pressure of the left strut")
P_4r = _q("P_4r", PRESSURE, "Pa", "gas pressure of the right strut")
dx_dtheta = _q("dx_dtheta", LENGTH, "m/rad", "heave per roll angle in eqs 2.95-2.96", real=True)


def declare(name: str, dim: Dim, unit: str, description: str, **assumptions) -> sp.Symbol:
    """Create (or return) the registered symbol ``name``: for symbols made per layout."""
    return _q(name, dim, unit, description, **assumptions)


def by_name(name: str) -> sp.Symbol:
    """The registered symbol called ``name``."""
    for s in _REGISTRY:
        if s.name == name:
            return s
    raise KeyError(f"no symbol named {name!r}")


def quantity(s: sp.Symbol) -> Quantity:
    """Return the registered :class:`Quantity` of symbol ``s``."""
    try:
        return _REGISTRY[s]
    except KeyError:
        raise KeyError(f"symbol {s} has no registered dimension") from None

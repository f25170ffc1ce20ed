"""The thesis' strut pairs: its three printed layouts as circuits, and the roll plane's kinematics.

The thesis derives one model per layout (sections 2.4.1-2.4.7); here each layout is the circuit of
its preset (``hpmodel/circuits``: UC for ``unconnected``, IC-I for ``cross_13``, IC-IIa for
``cross_23``), derived by the one derivation of every circuit (:mod:`derive.network`). The closed forms
(:mod:`derive.closed_form`) and the errata (:mod:`derive.errata`) compare these with the printed
equations; the restrictions below set the roll plane's pure vertical and pure roll motions (eq 2.105).
"""

from __future__ import annotations

from derive import network
from derive.symbols import L_s, P_4l, P_4r, theta, v, v_l, v_r, x, x_l, x_r
from hpmodel import circuit as hc

SIDES = ("l", "r")
#: the thesis' printed layouts, each the ``published`` key of its presets
LAYOUTS = ("unconnected", "cross_13", "cross_23")
POSITION = {"l": x_l, "r": x_r}
#: gas pressures as unknowns (compressible oil): chamber 4 of each strut
GAS = {"l": P_4l, "r": P_4r}
VELOCITY = {"l": v_l, "r": v_r}


def circuit(layout: str) -> hc.Circuit:
    """The first preset whose printed equations are those of ``layout`` (UC, IC-I, IC-IIa)."""
    for name in hc.presets():
        if hc.preset(name).published == layout:
            return hc.preset(name)
    raise KeyError(f"unknown layout {layout!r}; valid: {', '.join(LAYOUTS)}")


def derive(layout: str) -> network.Network:
    """The derived incompressible model of the thesis layout ``layout`` (:func:`derive.network.derive`)."""
    return network.derive(circuit(layout))


def vertical(expr):
    """Restrict ``expr`` to pure vertical (in-phase) motion ``x_l = x_r = x``, ``v_l = v_r = v``."""
    return expr.subs({x_l: x, x_r: x, v_l: v, v_r: v})


def roll(expr, omega=None, heave=0):
    """Restrict ``expr`` to roll ``x_l = heave - L_s theta``, ``x_r = heave + L_s theta`` (eq 2.105).

    With ``omega`` given, velocities follow as ``v_l = -L_s omega``, ``v_r = L_s omega``.
    """
    subs = {x_l: heave - L_s * theta, x_r: heave + L_s * theta}
    if omega is not None:
        subs.update({v_l: -L_s * omega, v_r: L_s * omega})
    return expr.subs(subs)

"""The spectral answer of a linear vehicle against the mean of long time-domain runs (issue 24): UC with a laminar
pipe for each orifice (Hagen-Poiseuille, a linear damper), on a class-B road where no physical limit is reached,
so that the statistical linearisation is exact but for the gas springs' small nonlinearity."""

import pytest

from hpmodel import spectral, vehicle
from hpmodel.params import Parameters

BRANCH = """
[[branches]]
kind = "pipe"
from = "SIDE.1"
to = "SIDE.CHAMBER"
diameter = 0.008
length = 1.0
"""
TEXT = """schema = 1
name = "UC-LAMINAR"
description = "UC with a laminar pipe for each orifice: a linear damper in each strut"
plane = "roll"
[struts.left]
type = "I"
[struts.right]
type = "I"
""" + "".join(
    BRANCH.replace("SIDE", side).replace("CHAMBER", chamber) for side in ("left", "right") for chamber in "23"
)


@pytest.mark.slow  # 25 s: the derivation, then 4 roads of 30 s
def test_a_linear_vehicle_s_spectral_rms_is_the_mean_of_long_time_runs(derive_text):
    system = vehicle.VehicleSystem(derive_text(TEXT), Parameters())
    answer = spectral.ride(system, "B", 15.0)
    judge = spectral.time_domain(system, "B", 15.0, seeds=4, duration=30.0)
    assert not judge["limits"] and not answer.warnings  # linear throughout: no stop, lift-off or cavitation
    # reference: the time domain's mean, within 3 of its standard errors and 1 % for the gas springs' nonlinearity
    # (measured: 0.5 % on the weighted vertical acceleration, within one standard error)
    for key in spectral.CHECK_KEYS:
        mean, error = judge["metrics"][key], judge["standard_error"][key]
        assert abs(answer.metrics[key] - mean) <= 3 * error + 0.01 * mean, key

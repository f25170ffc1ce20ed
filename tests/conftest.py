"""Shared fixtures and the tolerances of the test suite (kept in one place)."""
import numpy as np
import pytest

from hpmodel.params import Parameters

#: relative tolerance for thesis table values (issue #2: within 0.5 %)
TABLE_REL = 0.005
#: relative agreement between generated CasADi code and direct sympy evaluation
CODEGEN_REL = 1e-10
#: absolute power-balance tolerance [W] at forces of order 1e4 N and velocities of order 1 m/s
POWER_ABS = 1e-6

CONFIGS = ("UC", "UC-RB", "IC-I", "IC-II", "IC-IIa")
MODELS = ("derived", "published")


@pytest.fixture
def params():
    return Parameters()


@pytest.fixture
def rng():
    return np.random.default_rng(20181)

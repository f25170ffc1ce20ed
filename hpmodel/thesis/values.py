"""Values the thesis reports, with their sources, for the reproduction report.

Tests keep their own copies of the reference values (a test never takes its
expected value from the code under test).
"""

from __future__ import annotations

__all__ = [
    "LOAD_FACTORS",
    "REL_TOL",
    "SECTION_4_3_1",
    "SECTION_4_3_2",
    "SECTION_4_5",
    "SECTION_4_5_PEAKS",
    "TABLE_3_3",
    "TABLE_3_4",
    "TEXT",
    "TIME_REL_TOL",
]

#: Table 3.3, per strut (load, rate) and per strut pair (roll stiffness)
TABLE_3_3 = {
    "load_capacity_kg": {"UC": 4437.04, "UC-RB": 4437.04, "IC-I": 4437.04, "IC-II": 4437.04, "IC-IIa": 4437.04},
    "vertical_rate_n_per_m": {c: 406.7e3 for c in ("UC", "UC-RB", "IC-I", "IC-II", "IC-IIa")},
    "roll_stiffness_nm_per_rad": {"UC": 520.6e3, "UC-RB": 851.8e3, "IC-I": 1023e3, "IC-II": 851.8e3, "IC-IIa": 851.8e3},
}

#: Table 3.4: static load [kN] -> (with RHV: omega_n [rad/s], K [kN/m], x [m]; without RHV: same)
TABLE_3_4 = {
    65.3: ((9.44, 604.5, 0.11), (10.90, 805.7, 0.08)),
    54.4: ((9.44, 505.6, 0.11), (10.21, 592.0, 0.09)),
    43.5: ((9.44, 406.7, 0.11), (9.44, 406.7, 0.11)),
    32.6: ((9.44, 307.7, 0.11), (8.53, 251.4, 0.13)),
    21.8: ((9.44, 208.8, 0.11), (7.41, 128.8, 0.17)),
}

#: Table 3.4 loads as multiples of the nominal load (section 3.2: +-25 %, +-50 %)
LOAD_FACTORS = (1.5, 1.25, 1.0, 0.75, 0.5)

#: statements of section 3.2 checked in the report: (label, source, value)
TEXT = {
    "natural_frequency_hz": ("vertical natural frequency", "section 3.2, after eq 3.4", 1.5),
    "gas_volume_type_i_m3": ("static gas volume, type I", "section 3.2, after Table 3.4", 0.0018),
    "gas_volume_type_ii_m3": ("static gas volume, type II", "section 3.2, after Table 3.4", 0.0022),
    "roll_ic2_below_ic1": ("IC-II/IIa static roll stiffness below IC-I (fraction)", "section 3.2.1", 0.17),
    "roll_ic2_below_ic1_e7e8": ("the same with compressible oil, E = 7e8 Pa", "section 3.2.1 (14.7-16.5 %)", 0.165),
    "roll_ic2_below_ic1_e7e7": ("the same with compressible oil, E = 7e7 Pa", "section 3.2.1 (14.7-16.5 %)", 0.147),
}

#: relative tolerance for table cells, and absolute for values printed to 0.01
REL_TOL = 0.005

#: section 4.3 statements: (configuration, damping valves?) -> value
SECTION_4_3_1 = {  # lateral step, 3 m/s^2: peak sprung roll [rad] and roll frequency [Hz]
    "peak_roll_rad": {"UC": 0.06, "UC-RB": 0.05, "IC-I": 0.027, "IC-II": 0.031, "IC-IIa": 0.035},
    "roll_frequency_hz": {"UC": 0.63, "UC-RB": 0.68, "IC-I": 0.92, "IC-II": 0.83, "IC-IIa": 0.85},
}
SECTION_4_3_2 = {  # bumps (eq 4.3)
    # in phase: second peak of the sprung acceleration [m/s^2], without and with damping valves
    "second_acceleration_peak": {
        ("UC", False): 7.34,
        ("UC-RB", False): 7.34,
        ("UC", True): 6.54,
        ("UC-RB", True): 6.54,
    },
    # in phase: magnitude of the negative acceleration peak near 0.87 s [m/s^2]
    "negative_acceleration_peak": {
        ("IC-I", False): 7.84,
        ("IC-II", False): 7.84,
        ("IC-I", True): 5.82,
        ("IC-II", True): 5.82,
    },
    # out of phase: peak sprung roll [rad]
    "peak_roll_rad": {("UC", False): 0.09, ("UC-RB", False): 0.075},
    # out of phase: peak sprung roll acceleration [rad/s^2]
    "peak_roll_acceleration": {
        ("IC-I", False): 3.22,
        ("IC-I", True): 2.44,
        ("IC-II", False): 4.10,
        ("IC-II", True): 2.80,
        ("IC-IIa", False): 4.10,
        ("IC-IIa", True): 2.80,
    },
}
#: relative tolerance of the chapter-4 values (read from figures and rounded in the text)
TIME_REL_TOL = 0.1

#: section 4.5, Tables 4.1-4.4: frequency [Hz] of the peak transmissibility, by (mode, body) and
#: (configuration, valves); Tables 4.1-4.2 give one column for UC/UC-Rollbar and one for IC-I/IC-II
SECTION_4_5 = {
    ("vertical", "sprung"): {
        ("UC", "none"): 1.2,
        ("IC-I", "none"): 1.0,
        ("IC-IIa", "none"): 1.0,
        ("UC", "damping"): 1.2,
        ("IC-I", "damping"): 1.15,
        ("IC-IIa", "damping"): 1.0,
        ("IC-I", "interconnection"): 1.15,
        ("IC-IIa", "interconnection"): 1.0,
    },
    ("vertical", "unsprung"): {
        ("UC", "none"): 4.5,
        ("IC-I", "none"): 4.2,
        ("IC-IIa", "none"): 4.05,
        ("UC", "damping"): 9.8,
        ("IC-I", "damping"): 10.8,
        ("IC-IIa", "damping"): 10.4,
        ("IC-I", "interconnection"): 3.7,
        ("IC-IIa", "interconnection"): 3.6,
    },
    ("roll", "sprung"): {
        **{
            (c, v): f
            for c, f in (("UC", 0.63), ("UC-RB", 0.68), ("IC-I", 0.92), ("IC-II", 0.83), ("IC-IIa", 0.85))
            for v in ("none", "damping")
        },
        ("IC-I", "interconnection"): 0.92,
        ("IC-II", "interconnection"): 0.83,
        ("IC-IIa", "interconnection"): 0.85,
    },
    ("roll", "unsprung"): {
        ("UC", "none"): 5.55,
        ("UC-RB", "none"): 5.6,
        ("IC-I", "none"): 3.1,
        ("IC-II", "none"): 3.2,
        ("IC-IIa", "none"): 4.1,
        ("UC", "damping"): 12.8,
        ("UC-RB", "damping"): 12.8,
        ("IC-I", "damping"): 3.3,
        ("IC-II", "damping"): 3.24,
        ("IC-IIa", "damping"): 4.4,
        ("IC-I", "interconnection"): 3.2,
        ("IC-II", "interconnection"): 3.26,
        ("IC-IIa", "interconnection"): 4.8,
    },
}
#: section 4.5 text: peak vertical transmissibility of the sprung mass without valves
SECTION_4_5_PEAKS = {"UC": 2.15, "IC-I": 1.8}

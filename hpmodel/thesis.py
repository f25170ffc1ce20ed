"""Values the thesis reports, with their sources, for the reproduction report.

Tests keep their own copies of the reference values (a test never takes its
expected value from the code under test).
"""
from __future__ import annotations

#: Table 3.3, per strut (load, rate) and per strut pair (roll stiffness)
TABLE_3_3 = {
    "load_capacity_kg": {"UC": 4437.04, "UC-RB": 4437.04, "IC-I": 4437.04, "IC-II": 4437.04, "IC-IIa": 4437.04},
    "vertical_rate_n_per_m": {c: 406.7e3 for c in ("UC", "UC-RB", "IC-I", "IC-II", "IC-IIa")},
    "roll_stiffness_nm_per_rad": {"UC": 520.6e3, "UC-RB": 851.8e3, "IC-I": 1023e3, "IC-II": 851.8e3,
                                  "IC-IIa": 851.8e3},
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

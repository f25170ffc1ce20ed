"""hpmodel: verified models of roll-coupled hydro-pneumatic suspensions.

Implements the models of N. Sundaresan, *A study of negative feedback damping
property of roll-coupled hydro-pneumatic suspensions*, MASc thesis, Concordia
University, 2018, in two forms: ``derived`` (from the stated assumptions, the
default) and ``published`` (the printed equations). Submodules:

``params``   parameters (Tables 3.1, 3.2), TOML overrides, validation and cross-checks
``inputs``   what enters: arguments, typed numbers, CSV and TOML files, checked at the boundary
``configs``  UC, UC-RB, IC-I, IC-II, IC-IIa presets
``model``    the generated CasADi functions
``statics``  static properties (Tables 3.3, 3.4; Figs 3.2-3.7)
``errata``   where the printed equations differ from the derivation
``reproduce`` every reproduced table and figure
``cli``      the ``hpmodel`` command
"""

__version__ = "0.1.0"

"""The symbolic derivation (sympy) of the suspension and vehicle equations, emitted as the stamped CasADi
builders of ``generated/`` by ``python -m derive``; the runtime :mod:`hpmodel` never imports it."""

"""Access to the generated CasADi functions of both models.

The runtime never imports sympy: it imports ``hpmodel.generated.<model>``,
checks the file's stamp (no hand edits, same casadi minor version), builds
each ``casadi.Function`` once, and assembles input vectors by name from the
generated ``SIGNATURES``.
"""
from __future__ import annotations

import importlib
from functools import cache
from pathlib import Path

import casadi as ca
import numpy as np

from hpmodel import configs, stamp
from hpmodel.configs import Configuration
from hpmodel.params import ParameterError, Parameters

MODELS = ("derived", "published")
#: generated module of the laws both models share
COMMON = "common"


class ModelError(RuntimeError):
    """A generated module is missing, stale or edited, or an evaluation failed."""


def check_model(model: str) -> None:
    """Raise ``ValueError`` unless ``model`` is one of :data:`MODELS`."""
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; valid: {', '.join(MODELS)}")


@cache
def module(model: str):
    """The generated module of ``model`` (or :data:`COMMON`), after checking its stamp."""
    if model != COMMON:
        check_model(model)
    mod = importlib.import_module(f"hpmodel.generated.{model}")
    text = Path(mod.__file__).read_text()
    problems = stamp.content_problems(text)
    fields, _ = stamp.parse(text) or ({"versions": ""}, "")
    minor = ".".join(ca.__version__.split(".")[:2])
    if f"casadi {minor}" not in fields["versions"]:
        problems.append(f"generated for {fields['versions']}, but casadi {ca.__version__} is installed")
    if problems:
        raise ModelError(f"{mod.__file__}: " + "; ".join(problems) + " (run `python -m derive`)")
    return mod


@cache
def function(model: str, name: str) -> ca.Function:
    """The generated ``casadi.Function`` ``name`` of ``model``."""
    mod = module(model)
    if name not in mod.SIGNATURES:
        raise ModelError(f"{model} model has no function {name!r}")
    return getattr(mod, name)()


def labels(model: str, name: str, port: str, kind: str = "inputs") -> list[str]:
    """Entry labels of input (or output) ``port`` of function ``name``."""
    return [label for label, _ in module(model).SIGNATURES[name][kind][port]]


def _ordered(model: str, name: str, port: str, values: dict) -> list:
    names = labels(model, name, port)
    missing = [k for k in names if k not in values]
    if missing:
        raise ModelError(f"{model}.{name}: no value for {', '.join(missing)}")
    return [values[k] for k in names]


def vector(model: str, name: str, port: str, values: dict[str, float]) -> np.ndarray:
    """Input vector of ``port`` assembled from ``values`` by label (numbers only: CasADi turns a
    symbol into NaN without a word, so a symbolic value is refused; see :func:`symbolic_vector`)."""
    ordered = _ordered(model, name, port, values)
    symbolic = [k for k, v in zip(labels(model, name, port), ordered)
                if isinstance(v, (ca.SX, ca.MX)) and not v.is_constant()]
    if symbolic:
        raise ModelError(f"{model}.{name}: {', '.join(symbolic)} symbolic where numbers are needed")
    return np.array([float(v) for v in ordered])


def symbolic_vector(model: str, name: str, port: str, values: dict) -> ca.SX:
    """As :func:`vector`, for values that may be CasADi symbols (fits, identification)."""
    return ca.vertcat(*_ordered(model, name, port, values))


def evaluate(model: str, name: str, **inputs) -> dict[str, np.ndarray]:
    """Call function ``name`` with named inputs; return named outputs as flat arrays.

    Raises
    ------
    ModelError
        If any output is not finite, naming the outputs and the inputs.
    """
    f = function(model, name)
    out = f.call({k: ca.DM(np.atleast_1d(v)) for k, v in inputs.items()})
    result = {k: np.array(v.full()).ravel() for k, v in out.items()}
    bad = [k for k, v in result.items() if not np.all(np.isfinite(v))]
    if bad:
        raise ModelError(f"{model}.{name} returned non-finite {', '.join(bad)} for inputs "
                         + ", ".join(f"{k}={np.atleast_1d(v).tolist()}" for k, v in inputs.items()))
    return result


def values(config: Configuration, params: Parameters, model: str) -> dict[str, float]:
    """Symbol values of ``config`` with the nominal static design of ``model``."""
    vals = configs.parameter_values(config, params)
    state = evaluate(model, "design", p=vector(model, "design", "p", vals))["state"]
    vals.update(zip(labels(model, "design", "state", "outputs"), state))
    if not vals["p_v"] < vals["P_40"]:
        raise ParameterError(f"fluid.vapour_pressure = {vals['p_v']!r} Pa is out of range: valid range is "
                             f"[0, {vals['P_40']:.6g}) Pa, below the static gas pressure P_40 of {config.name}")
    if not vals["P_C"] >= vals["P_a"]:
        raise ParameterError(f"{config.name}: the gas charge pressure P_C = {vals['P_C']:.6g} Pa is below "
                             f"fluid.atmospheric_pressure = {vals['P_a']:.6g} Pa: no strut is charged below the "
                             f"atmosphere (the static load {vals['W']:.6g} N per strut is too light for the areas)")
    if not vals["E"] > vals["n"] * vals["P_40"]:
        raise ParameterError(f"fluid.bulk_modulus = {vals['E']:.6g} Pa is out of range: valid range is above the "
                             f"static gas's own bulk modulus n P_40 = {vals['n'] * vals['P_40']:.6g} Pa of "
                             f"{config.name} (oil softer than the gas: no hydro-pneumatic strut)")
    return vals

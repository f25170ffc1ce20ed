"""Access to the generated CasADi functions of both models.

The runtime never imports sympy: it imports ``hpmodel.generated.<model>``,
checks the file's stamp (no hand edits, same casadi minor version), builds
each ``casadi.Function`` once, and assembles input vectors by name from the
generated ``SIGNATURES``.

A circuit of the user's (not a preset) has its functions in a module of its own that
``hpmodel circuit derive FILE`` writes into the user cache (:func:`circuit_module_path`,
``$HPMODEL_CACHE`` or ``~/.cache/hpmodel``); :func:`register` loads it (same checks), after which
its functions are found by name like the package's.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
from functools import cache, lru_cache
from pathlib import Path
from types import ModuleType

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from hpmodel import configs, stamp
from hpmodel.circuit import Circuit, CircuitError
from hpmodel.params import ParameterError, Parameters

__all__ = [
    "cache_folder",
    "check_model",
    "CHECKOUT_GENERATED",
    "circuit_module_path",
    "COMMON",
    "evaluate",
    "FULL",
    "function",
    "has",
    "generated",
    "labels",
    "ModelError",
    "MODELS",
    "module",
    "register",
    "signature",
    "static_pressure",
    "symbolic_vector",
    "values",
    "vector",
]

MODELS = ("derived", "published")
#: generated module of the laws both models share
COMMON = "common"
#: generated module of the two-axle vehicles and the four-wheel circuits (derived model)
FULL = "full"


class ModelError(RuntimeError):
    """A generated module is missing, stale or edited, or an evaluation failed."""


def check_model(model: str) -> None:
    """Raise ``ValueError`` unless ``model`` is one of :data:`MODELS`."""
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r}; valid: {', '.join(MODELS)}")


def _checked(path: Path, fix: str) -> None:
    """Refuse a generated file without its stamp, edited by hand or made for another casadi."""
    text = path.read_text()
    problems = stamp.content_problems(text)
    fields, _ = stamp.parse(text) or ({"versions": ""}, "")
    minor = ".".join(ca.__version__.split(".")[:2])
    if f"casadi {minor}" not in fields["versions"]:
        problems.append(f"generated for {fields['versions']}, but casadi {ca.__version__} is installed")
    if problems:
        raise ModelError(f"{path}: " + "; ".join(problems) + f" ({fix})")


#: where a checkout keeps the generated modules (an installed hpmodel has them as ``hpmodel.generated``)
CHECKOUT_GENERATED = Path(__file__).resolve().parent.parent / "generated"


@cache
def module(model: str) -> ModuleType:
    """The generated module of ``model`` (or :data:`COMMON`), after checking its stamp (:func:`generated`)."""
    if model not in (COMMON, FULL):
        check_model(model)
    return generated(model)


@cache
def generated(name: str) -> ModuleType:
    """The generated module ``name`` (``derived``, ``published``, ``common``, ``errata``), its stamp checked: the
    installed package's ``hpmodel.generated`` (pyproject maps the top-level ``generated/`` there), or a
    checkout's ``generated/``."""
    try:
        mod = importlib.import_module(f"hpmodel.generated.{name}")
    except ModuleNotFoundError:
        path = CHECKOUT_GENERATED / f"{name}.py"
        if not path.is_file():
            raise ModelError(
                f"no generated module {name!r}: neither hpmodel.generated nor {path} (run "
                "`python -m derive` in a checkout, or reinstall hpmodel)"
            ) from None
        spec = importlib.util.spec_from_file_location(f"hpmodel.generated.{name}", path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
    _checked(Path(mod.__file__), "run `python -m derive`")
    return mod


#: the modules of the user's circuits loaded so far (:func:`register`), by circuit key: (module, the modification
#: time of its file when read)
_CIRCUITS: dict = {}


def cache_folder() -> Path:
    """Where the modules of the user's circuits go: ``$HPMODEL_CACHE``, else ``$XDG_CACHE_HOME/hpmodel`` or
    ``~/.cache/hpmodel``."""
    if os.environ.get("HPMODEL_CACHE"):
        return Path(os.environ["HPMODEL_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "hpmodel"


def circuit_module_path(circuit: Circuit) -> Path:
    """The module of a user's circuit in the cache: named by its key (its name and the hash of its file)."""
    return cache_folder() / "circuits" / f"{circuit.key}.py"


def register(circuit: Circuit) -> None:
    """Make the functions of ``circuit`` available by name (a preset's are in the package already); a user's
    circuit must have been derived (``hpmodel circuit derive FILE``); its module is read again once it has been
    rewritten (derived again, with the thermal gas's functions say)."""
    if circuit.is_preset or circuit.published:
        return
    path = circuit_module_path(circuit)
    if circuit.key in _CIRCUITS and (not path.is_file() or _CIRCUITS[circuit.key][1] == path.stat().st_mtime_ns):
        return
    if not path.is_file():
        raise CircuitError(
            f"{circuit.source}: circuit {circuit.name!r} is not derived yet: run `hpmodel circuit derive "
            f"{circuit.source}` (it needs sympy: pip install 'hpmodel[derive]'), then run this again"
        )
    _checked(path, f"run `hpmodel circuit derive {circuit.source}` again")
    spec = importlib.util.spec_from_file_location(f"hpmodel_circuit_{circuit.key}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    _CIRCUITS[circuit.key] = (mod, path.stat().st_mtime_ns)


def _home(model: str, name: str):
    """The module that holds function ``name`` of ``model``: the package's, or a registered circuit's."""
    mod = module(model)
    if name in mod.SIGNATURES:
        return mod
    if model == "derived" and name in generated(FULL).SIGNATURES:
        return generated(FULL)
    for user, _ in _CIRCUITS.values():
        if model == "derived" and name in user.SIGNATURES:
            return user
    raise ModelError(f"{model} model has no function {name!r}")


def has(model: str, name: str) -> bool:
    """Whether ``model`` has the generated function ``name`` (the package's, or a registered circuit's)."""
    try:
        _home(model, name)
    except ModelError:
        return False
    return True


@cache
def function(model: str, name: str) -> ca.Function:
    """The generated ``casadi.Function`` ``name`` of ``model``."""
    return getattr(_home(model, name), name)()


def signature(model: str, name: str) -> dict:
    """Labels and units of every port of function ``name`` (the generated ``SIGNATURES`` entry)."""
    return _home(model, name).SIGNATURES[name]


def labels(model: str, name: str, port: str, kind: str = "inputs") -> list[str]:
    """Entry labels of input (or output) ``port`` of function ``name``."""
    return [label for label, _ in signature(model, name)[kind][port]]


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
    symbolic = [
        k for k, v in zip(labels(model, name, port), ordered) if isinstance(v, (ca.SX, ca.MX)) and not v.is_constant()
    ]
    if symbolic:
        raise ModelError(f"{model}.{name}: {', '.join(symbolic)} symbolic where numbers are needed")
    return np.array([float(v) for v in ordered])


def symbolic_vector(model: str, name: str, port: str, values: dict) -> ca.SX:
    """As :func:`vector`, for values that may be CasADi symbols (fits, identification)."""
    return ca.vertcat(*_ordered(model, name, port, values))


def evaluate(model: str, name: str, **inputs: ArrayLike) -> dict[str, np.ndarray]:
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
        raise ModelError(
            f"{model}.{name} returned non-finite {', '.join(bad)} for inputs "
            + ", ".join(f"{k}={np.atleast_1d(v).tolist()}" for k, v in inputs.items())
        )
    return result


def static_pressure(config: Circuit, values: dict, node: str) -> object:
    """The static pressure [Pa] of the region of ``node`` (a node's name) in ``values``: ``P_0_<region>``, or the
    presets' ``P_40`` (numbers, or CasADi expressions where the static design is free)."""
    region = next(r.name for r in config.regions if node in r.nodes)
    return values.get(f"P_0_{region}", values.get("P_40"))


def values(config: Circuit, params: Parameters, model: str) -> dict[str, float]:
    """Symbol values of circuit ``config`` with the nominal static design of ``model``: the thesis' design
    (``P_40``, ``V_40``, the charge ``V_C``, ``P_C``; eqs 2.6, 3.1-3.4) for the presets, and in the derived
    model the circuit's own (``design_<key>``: each region's static pressure, each gas volume). A copy of the
    values computed once per circuit, parameter set and model."""
    register(config)
    return dict(_values(config, params, model))


@lru_cache(maxsize=256)
def _values(config: Circuit, params: Parameters, model: str) -> dict[str, float]:
    vals = configs.parameter_values(config, params)
    if config.published:
        state = evaluate(model, "design", p=vector(model, "design", "p", vals))["state"]
        vals.update(zip(labels(model, "design", "state", "outputs"), state))
    elif model == "published":
        raise CircuitError(
            f"{config.source}: the published model exists for the thesis' circuits only "
            f"({', '.join(configs.PRESETS)}); use the derived model"
        )
    name = f"design_{config.key}"
    if model == "derived":
        state = evaluate(model, name, p=vector(model, name, "p", vals))["state"]
        vals.update(zip(labels(model, name, "state", "outputs"), state))
    lowest = min(v for k, v in vals.items() if k == "P_40" or k.startswith("P_0_"))
    if not vals["p_v"] < lowest:
        raise ParameterError(
            f"fluid.vapour_pressure = {vals['p_v']!r} Pa is out of range: valid range is "
            f"[0, {lowest:.6g}) Pa, below the lowest static gas pressure of {config.name}"
        )
    if "P_C" in vals and not vals["P_C"] >= vals["P_a"]:
        raise ParameterError(
            f"{config.name}: the gas charge pressure P_C = {vals['P_C']:.6g} Pa is below "
            f"fluid.atmospheric_pressure = {vals['P_a']:.6g} Pa: no strut is charged below the "
            f"atmosphere (the static load {vals['W']:.6g} N per strut is too light for the areas)"
        )
    if not vals["E"] > vals["n"] * lowest:
        raise ParameterError(
            f"fluid.bulk_modulus = {vals['E']:.6g} Pa is out of range: valid range is above the "
            f"static gas's own bulk modulus n P = {vals['n'] * lowest:.6g} Pa of "
            f"{config.name} (oil softer than the gas: no hydro-pneumatic strut)"
        )
    return vals

"""Fixtures of the derivation tests: a user cache of their own, and circuits derived into it in-process."""

import os

import pytest

from hpmodel import circuit as hc
from hpmodel import model as hm


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """A user cache of its own (``$HPMODEL_CACHE``) for the circuits these tests derive."""
    folder = tmp_path_factory.mktemp("cache")
    old = os.environ.get("HPMODEL_CACHE")
    os.environ["HPMODEL_CACHE"] = str(folder)
    yield folder
    if old is None:
        del os.environ["HPMODEL_CACHE"]
    else:
        os.environ["HPMODEL_CACHE"] = old


@pytest.fixture(scope="module")
def derive_text(cache, tmp_path_factory):
    """Derive the circuit file ``text`` into the cache and register its functions; return the circuit."""
    from derive import circuits

    def derive(text: str) -> hc.Circuit:
        path = tmp_path_factory.mktemp("circuit") / "circuit.toml"
        path.write_text(text)
        c = hc.load(path)
        circuits.derive(c)
        hm.register(c)
        return c

    return derive

"""Shared test set-up.

1. Fixtures shared by the paper tests: a test module names its paper (``PAPER = "<id>"``,
   a registry id) and gets its parameter set, numeric model, symbolic system and errata diff.

2. Hypothesis profiles for the property tests (tests/test_properties.py).

``ci`` (the default, what ``make test`` and CI run): few examples, derandomized (the
same examples on every run and machine, so the suite stays deterministic), no example
database written.  ``long`` for a local search: ``pytest tests/test_properties.py
--hypothesis-profile=long`` (random examples, many more; failures are saved in
``.hypothesis/`` and replayed first next time; a failing example is shrunk).
"""
from functools import lru_cache

import pytest
from hypothesis import HealthCheck, Phase, settings

import bumplib as bl
from bumplib import papers, registry


@lru_cache(maxsize=None)
def _errata_diff(paper_id):
    return papers.errata_diff(paper_id)


def _paper(request):
    return registry.paper(request.module.PAPER)


@pytest.fixture(scope="module")
def params(request):
    return bl.load_params(_paper(request).params)


@pytest.fixture(scope="module")
def model(request, params):
    return _paper(request).model_module().build(params)


@pytest.fixture(scope="module")
def sym(request):
    return _paper(request).model_module().system()


@pytest.fixture
def errata_diff(request):
    """The paper's term-by-term errata diff (computed once per session; a copy per test)."""
    return _errata_diff(_paper(request).id).copy()


# (ci does not shrink a failing example: that can take minutes; it prints the example)
settings.register_profile("ci", max_examples=25, derandomize=True, deadline=None,
                          database=None, print_blob=True,
                          phases=[Phase.explicit, Phase.generate],
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=300, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci")

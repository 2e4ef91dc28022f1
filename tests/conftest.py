"""Fixtures shared by the paper tests: a test module names its paper (``PAPER = "<id>"``,
a registry id) and gets its parameter set, numeric model, symbolic system and errata diff."""
from functools import lru_cache

import pytest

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

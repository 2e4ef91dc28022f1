"""Hypothesis profiles for the property tests (tests/test_properties.py).

``ci`` (the default, what ``make test`` and CI run): few examples, derandomized (the
same examples on every run and machine, so the suite stays deterministic), no example
database written.  ``long`` for a local search: ``pytest tests/test_properties.py
--hypothesis-profile=long`` (random examples, many more; failures are saved in
``.hypothesis/`` and replayed first next time; a failing example is shrunk).
"""
from hypothesis import HealthCheck, Phase, settings

# (ci does not shrink a failing example: that can take minutes; it prints the example)
settings.register_profile("ci", max_examples=25, derandomize=True, deadline=None,
                          database=None, print_blob=True,
                          phases=[Phase.explicit, Phase.generate],
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("long", max_examples=300, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci")

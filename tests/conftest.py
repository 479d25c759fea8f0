"""Shared test configuration: the ``spec`` marker and hypothesis profiles.

Every test cites the clauses it checks with ``@pytest.mark.spec("DET-1", ...)``
(or a module-level ``pytestmark``); ``tests/test_clause_coverage.py`` fails if
a MUST clause is cited by no test.

Hypothesis profiles: ``dev`` (default, quick) and ``ci`` (more examples),
picked with ``HYPOTHESIS_PROFILE``.
"""

import os

from hypothesis import HealthCheck, settings

settings.register_profile("dev", max_examples=60, deadline=None)
settings.register_profile("ci", max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "dev"))


def pytest_configure(config):
    config.addinivalue_line("markers", "spec(*ids): the spec clauses a test checks")

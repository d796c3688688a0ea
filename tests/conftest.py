"""Shared fixtures (explicit random generators, never global state), the tools marker and the CI rule on tools.

The external programs the tests run are found in one place, ``tests/_tools.py``; a test names the ones it
needs with ``@pytest.mark.tools(...)`` (or ``_tools.needs(...)``) and skips, saying which is not found,
where one is missing. CI sets ``STABNOISE_REQUIRE_TOOLS=1``: there such a skip fails instead.

The tests run in parallel (``-n 2``, pytest-xdist, in pyproject.toml's addopts): a test writes only under
its ``tmp_path``, listens only on ports the system picks, and relies on no other test having run.
"""

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

import _tools

#: Set by CI, which installs every compiler, browser and runtime the tests use: there a test that would skip
#: for a missing tool (a skip reason saying "... not found") fails instead, so a broken install cannot pass.
REQUIRE_TOOLS = os.environ.get("STABNOISE_REQUIRE_TOOLS") == "1"

# Hypothesis profiles, chosen with HYPOTHESIS_PROFILE: "deterministic" (the default), the same examples
# on every run and no example database (reproducible, and nothing shared between parallel workers);
# "explore", new random examples on every run, many more of them (run it by hand: HYPOTHESIS_PROFILE=explore).
settings.register_profile(
    "deterministic", derandomize=True, database=None, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("explore", derandomize=False, max_examples=1000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "deterministic"))


@pytest.fixture
def rng():
    return np.random.default_rng(20070901)


def pytest_collection_modifyitems(config, items):
    """Skip a test whose ``tools`` marker names a program that is not found, with the registry's reason."""
    for item in items:
        for mark in item.iter_markers("tools"):
            reason = _tools.missing(*mark.args)
            if reason is not None:
                item.add_marker(pytest.mark.skip(reason=reason))


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if REQUIRE_TOOLS and report.skipped and "not found" in str(report.longrepr):
        report.outcome = "failed"
        report.longrepr = f"a tool this run requires is missing (STABNOISE_REQUIRE_TOOLS=1): {report.longrepr}"

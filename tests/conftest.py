"""Shared fixtures (explicit random generators, never global state) and the CI rule on missing tools."""

import os

import numpy as np
import pytest

#: Set by CI, which installs every compiler, browser and runtime the tests use: there a test that would skip
#: for a missing tool (a skip reason saying "... not found") fails instead, so a broken install cannot pass.
REQUIRE_TOOLS = os.environ.get("STABNOISE_REQUIRE_TOOLS") == "1"


@pytest.fixture
def rng():
    return np.random.default_rng(20070901)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if REQUIRE_TOOLS and report.skipped and "not found" in str(report.longrepr):
        report.outcome = "failed"
        report.longrepr = f"a tool this run requires is missing (STABNOISE_REQUIRE_TOOLS=1): {report.longrepr}"

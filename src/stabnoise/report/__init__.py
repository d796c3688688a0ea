"""Comparison reports: analyse noise kinds side by side and write ``report.json``, ``report.md`` and figures.

:func:`compare` measures a table (before and after stabilization) and any number of noise kinds with
:mod:`stabnoise.analysis`, each over independent seeds (every property a mean ± standard deviation, and
"better" or "worse" only beyond twice the combined uncertainty); :func:`write_report` writes what it
found into a folder:

- ``report.json`` — every number;
- ``report.md`` — one row per noise kind, one column per property of the paper's section 1, what the
  numbers say (including where stabilized noise is *not* better), and the figures embedded;
- ``figure4.png``, ``spectra.png``, ``radial.png``, ``histograms.png``, ``samples.png``;
- ``spectra.npz`` — the power spectrum of each kind's first seed, one array per kind (one whole period,
  or the average of the tiles).

They are written as one group, all or none. A comparison of more than :data:`MAX_SAMPLES` noise samples
is refused before any work (:func:`check_work`).

This module is the home of these names; the work is done in private modules beside it, one job each:
the noise kinds a comparison names, their builders and the work limit (``_kinds``), the
properties it scores (``_properties``), the comparison and its findings (``_comparison``)
and the report's files (``_files``).
"""

# Besides the names of __all__, the tables of kinds and the Property class stay attributes of the
# module, as ``report.TABLE_KINDS``, which callers read.
from ._comparison import Comparison, compare
from ._files import prepare_output_dir, write_report
from ._kinds import (  # noqa: F401
    BASELINE_KINDS,
    BASELINE_TABLE_SIZE,
    MAX_SAMPLES,
    MODE_SEPARATOR,
    STABILIZED_PAIRS,
    TABLE_KINDS,
    TABLE_ROWS,
    check_kinds,
    check_work,
    noise_factory,
    split_kind,
)
from ._properties import PROPERTIES, Property  # noqa: F401

__all__ = [
    "BASELINE_KINDS",
    "MAX_SAMPLES",
    "PROPERTIES",
    "Comparison",
    "check_kinds",
    "check_work",
    "compare",
    "noise_factory",
    "prepare_output_dir",
    "split_kind",
    "write_report",
]

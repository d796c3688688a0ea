# pre-commit hooks (pip install pre-commit && pre-commit install): the style checks of CI, run on the files
# a commit changes. The revs are pinned; `pre-commit autoupdate` moves them (ruff's with the ruff CI runs).
repos:
  - repo: https://github.com/pre-commit/pre-commit-hooks
    rev: v5.0.0
    hooks:
      # The export templates, the reference data and the generated results are kept byte for byte as
      # their generators write them (the exports are compared byte for byte), so the fixers leave them.
      - id: trailing-whitespace
        exclude: ^(src/stabnoise/io/templates/|tests/data/|benchmarks/results/)
      - id: end-of-file-fixer
        exclude: ^(src/stabnoise/io/templates/|tests/data/|benchmarks/results/)
      - id: check-yaml
      - id: check-toml
      - id: check-added-large-files
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.8
    hooks:
      - id: ruff-check  # the rules of pyproject.toml [tool.ruff.lint]
      - id: ruff-format  # pyproject.toml [tool.ruff.format], once the tree has had its one-time reformat

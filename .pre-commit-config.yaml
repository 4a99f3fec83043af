# The checks that .ci/run makes before the tests, on every commit, with the tools the test extras
# installed into .venv (bash scripts/install.sh --test): pip install pre-commit; pre-commit install
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: .venv/bin/ruff check --fix
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format
        language: system
        types: [python]
      - id: mypy
        name: mypy (the Mitsuba-free layers, as pyproject.toml lists them)
        entry: .venv/bin/mypy
        language: system
        types: [python]
        pass_filenames: false

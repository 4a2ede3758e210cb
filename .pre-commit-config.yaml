# pre-commit install   (then ruff checks and formats every commit)
# The hooks run the ruff of the project's environment (.venv, pinned in requirements.txt), so
# they need no download: this machine reaches the package registries only.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: notebooks-without-checkpoints
        name: no .ipynb_checkpoints committed
        entry: .ipynb_checkpoints are build leftovers
        language: fail
        files: \.ipynb_checkpoints/

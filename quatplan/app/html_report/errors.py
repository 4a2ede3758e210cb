"""The report's one error: a notebook failed, or the report cannot be built."""

from __future__ import annotations


class ReportError(RuntimeError):
    """A notebook failed, or the report cannot be built; names the notebook and the cell."""

    def __init__(self, notebook: str, cell: int | None, message: str):
        self.notebook, self.cell, self.message = notebook, cell, message
        where = f"{notebook}, cell {cell}" if cell is not None else notebook
        super().__init__(f"{where}: {message}")

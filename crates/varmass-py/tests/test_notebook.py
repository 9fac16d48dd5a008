"""The tour notebook (examples/python/tour.ipynb) runs from top to bottom
(nbclient), so that it cannot rot."""

from __future__ import annotations

import pytest

from conftest import REPOSITORY

NOTEBOOK = REPOSITORY / "examples" / "python" / "tour.ipynb"


def test_the_tour_notebook_runs(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    errors = [
        output
        for cell in notebook.cells
        if cell.cell_type == "code"
        for output in cell.get("outputs", [])
        if output.get("output_type") == "error"
    ]
    assert not errors
    assert (tmp_path / "tsiolkovsky-vertical.png").exists()

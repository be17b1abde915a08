"""The example notebook runs, top to bottom, headless (nbclient), so it cannot rot."""

import os

import pytest

from conftest import ROOT


def test_python_tour_notebook_runs(tmp_path):
    # The `test` extra of python/pyproject.toml (.ci/run installs it): missing, the test fails
    # saying so, rather than skipping unseen.
    try:
        import nbclient
        import nbformat
    except ImportError as e:
        pytest.fail(f"the notebook test needs {e.name}: pip install nbclient nbformat ipykernel")
    path = ROOT / "examples" / "python_tour.ipynb"
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.output_type == "error"]
    assert not errors
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert len(images) >= 3, "the notebook draws the foam, the sheared foam and ln e"
    if os.environ.get("FROTH_WRITE_NOTEBOOK"):
        nbformat.write(nb, path)

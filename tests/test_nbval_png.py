"""nbval compares the notebooks' PNG outputs (tests/conftest.py), as pictures: a notebook whose
stored PNG differs from the one its cell draws by a visible patch fails; its copies with the
right PNG, or with one pixel one level off (another CPU's last bits, quatplan.app.sameness),
pass."""

import base64
import io
import shutil
import subprocess
import sys

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_notebook
from support import ROOT

DRAW = (
    "import io\nfrom IPython.display import Image, display\nfrom PIL import Image as I\n"
    "b = io.BytesIO()\nI.new('RGB', (40, 30), (10, 20, 30)).save(b, format='png')\n"
    "display(Image(b.getvalue()))"
)


@pytest.mark.slow  # a kernel and a pytest process
def test_a_changed_png_fails_nbval(tmp_path):
    from nbclient import NotebookClient

    nb = new_notebook(cells=[new_code_cell(DRAW)])
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    NotebookClient(nb, kernel_name="python3").execute()
    # in the project (build/ is not committed): pytest names a notebook by its path there
    folder = ROOT / "build" / f"nbval-png-{tmp_path.name}"
    folder.mkdir(parents=True, exist_ok=True)
    try:
        _check(nb, folder)
    finally:
        shutil.rmtree(folder)


def _check(nb, folder):
    from PIL import Image

    nbformat.write(nb, folder / "same.ipynb")
    out = nb.cells[0].outputs[0]
    drawn = out["data"]["image/png"]
    for name, pixels in (
        ("speck", [(3, 3)]),
        ("changed", [(x, y) for x in range(10, 16) for y in range(5, 11)]),
    ):
        img = Image.open(io.BytesIO(base64.b64decode(drawn))).convert("RGB")
        for xy in pixels:
            img.putpixel(xy, (11, 20, 30) if name == "speck" else (200, 20, 30))
        buf = io.BytesIO()
        img.save(buf, format="png")
        out["data"]["image/png"] = base64.b64encode(buf.getvalue()).decode("ascii")
        nbformat.write(nb, folder / f"{name}.ipynb")
    # with a test of tests/ collected, so that tests/conftest.py applies (as in the README's
    # test command)
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-n",
            "0",
            "-o",
            "addopts=",
            "-p",
            "no:cacheprovider",
            "--nbval",
            "--nbval-current-env",
            f"--rootdir={ROOT}",
            "tests/test_files.py::test_mode_is_checked",
            str(folder / "same.ipynb"),
            str(folder / "speck.ipynb"),
            str(folder / "changed.ipynb"),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert "1 failed, 3 passed" in r.stdout, r.stdout[-2000:]
    assert f"FAILED {(folder / 'changed.ipynb').relative_to(ROOT)}::Cell 0" in r.stdout
    assert "mismatch 'image/png'" in r.stdout

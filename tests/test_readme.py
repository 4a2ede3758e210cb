"""The README's example of the package runs, and prints what its comments say."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def _package_example() -> str:
    section = README.read_text().split("\n## The package\n", 1)[1]
    return section.split("```python\n", 1)[1].split("```", 1)[0]


def test_the_package_example_prints_what_its_comments_say():
    code = _package_example()
    # every print's comment names what it prints: "print(x)  # C2", "print(y)  # 3.097 (s)"
    expected = [m.group(1) for m in re.finditer(r"^print\(.*\)\s+# (\S+)", code, flags=re.M)]
    assert len(expected) >= 2
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(README), "exec"), {})
    assert out.getvalue().split() == expected

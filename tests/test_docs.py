"""The code in docs/maintainers.md runs as written: the guide cannot drift from the library."""

import re
from pathlib import Path

import pytest

GUIDE = Path(__file__).resolve().parents[1] / "docs" / "maintainers.md"
BLOCKS = re.findall(r"```python\n(.*?)```", GUIDE.read_text(encoding="utf-8"), flags=re.S)


def test_the_guide_has_examples():
    assert BLOCKS, "docs/maintainers.md should show its examples in ```python blocks"


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_guide_example_runs(index, capsys):
    exec(compile(BLOCKS[index], f"{GUIDE.name} block {index + 1}", "exec"), {})
    assert capsys.readouterr().err == ""

"""Execute lab notebooks from their .py sources and store the outputs in the paired .ipynb.

Usage: python tools/execute_labs.py labs/01_introduction.py [...]

Each lab runs top to bottom in a fresh kernel of this environment, in its own
folder, and the executed notebook (outputs and widget state) is written next to
the source. The .py file is never changed, so it stays the source of truth.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import jupytext
import nbclient

CELL_TIMEOUT = 300  # seconds; a lab's cells each take well under one


def execute(source: Path) -> float:
    """Run the lab ``source`` (.py) and write ``source.with_suffix('.ipynb')``; return seconds."""
    notebook = jupytext.read(source)
    client = nbclient.NotebookClient(
        notebook, timeout=CELL_TIMEOUT, kernel_name="python3",
        resources={"metadata": {"path": str(source.parent)}},
    )
    start = time.perf_counter()
    client.execute()
    elapsed = time.perf_counter() - start
    jupytext.write(notebook, source.with_suffix(".ipynb"), fmt="ipynb")
    return elapsed


def main(paths: list[str]) -> int:
    if not paths:
        print(__doc__)
        return 2
    for path in map(Path, paths):
        if path.suffix != ".py" or not path.is_file():
            print(f"not a lab source (.py): {path}", file=sys.stderr)
            return 2
        print(f"executing {path} ...", flush=True)
        print(f"  done in {execute(path):.1f} s -> {path.with_suffix('.ipynb')}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

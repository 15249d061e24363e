"""The first program of a run, inside the sandbox: copy the inputs into the scratch folder, start pytest.

``python -m course_lib.grading.inside INBOX WORK -- PYTEST-ARGUMENTS`` copies the
files of the read-only ``INBOX`` (the notebook to run, the lab's data files) into
the writable ``WORK`` folder, which becomes the kernel's working folder, and
replaces itself by ``python -m pytest PYTEST-ARGUMENTS``.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

__all__ = ["main"]


def main(argv: list[str]) -> int:
    """Copy ``argv[0]`` into ``argv[1]`` and exec pytest with the arguments after ``--``."""
    inbox, work = Path(argv[0]), Path(argv[1])
    arguments = argv[argv.index("--") + 1:]
    work.mkdir(parents=True, exist_ok=True)
    for path in sorted(inbox.iterdir()):
        if path.is_file():
            shutil.copyfile(path, work / path.name)
    os.chdir(work.parent)
    os.execv(sys.executable, [sys.executable, "-m", "pytest", *arguments])
    return 1  # not reached


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

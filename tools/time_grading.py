"""Time the grading of one submission: each lab's instructor notebook and its release, graded one at a time.

Usage: python tools/time_grading.py [LAB.ipynb ...] [--repeat N] [--no-sandbox]

Prints, per lab, the wall time of each graded submission (the whole pipeline of
``course-lab grade`` for one file: prepare, run in the sandbox, checks), the CPU time
of the processes it started (less sensitive to other work on the machine) and the
medians. Like ``course-lab grade``, it starts the check server once per lab, not per
submission; its own CPU time (importing the checks once) is printed separately.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import sys
import tempfile
from pathlib import Path

from course_lib.grading import RunOptions, grade_submission, load_lab, release_labs


def children_cpu() -> float:
    """CPU seconds (user and system) of the ended child processes so far."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("labs", nargs="*", default=sorted(str(p) for p in Path("labs").glob("[0-9][0-9]_*.ipynb")))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-sandbox", action="store_true")
    args = parser.parse_args(argv)
    extra = {}
    try:  # the sandboxed grader takes a sandbox setting; the earlier one did not
        from course_lib.grading import Sandbox
        extra = {"sandbox": None if args.no_sandbox else Sandbox.checked()}
    except ImportError:
        pass
    for path in map(Path, args.labs):
        lab = load_lab(path)
        if "sandbox" in extra:
            from course_lib.grading.checkcells import check_calls
            from course_lib.grading.evaluate import CheckServer
            extra["server"] = CheckServer(lab.path.parent, check_calls(lab), 60.0)
        with tempfile.TemporaryDirectory() as folder:
            release_labs([path], Path(folder))
            times = {"instructor": [], "release": []}
            cpu = []
            for _ in range(args.repeat):
                for name, submission in (("instructor", path), ("release", Path(folder) / path.name)):
                    before = children_cpu()
                    grade = grade_submission(lab, submission, RunOptions(cell_timeout=60), **extra)
                    cpu.append(children_cpu() - before)
                    times[name].append(grade.seconds)
                    print(f"{path.name} {name}: {grade.seconds:.2f} s, CPU {cpu[-1]:.2f} s "
                          f"({grade.total:g}/{lab.max_points:g} {grade.status})", flush=True)
        if "server" in extra:
            before = children_cpu()
            extra.pop("server").close()
            print(f"{path.name}: check server CPU {children_cpu() - before:.2f} s (once per lab and job)")
        every = times["instructor"] + times["release"]
        print(f"{path.name}: median {statistics.median(every):.2f} s per submission, CPU "
              f"{statistics.median(cpu):.2f} s "
              f"(instructor {statistics.median(times['instructor']):.2f} s, "
              f"release {statistics.median(times['release']):.2f} s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

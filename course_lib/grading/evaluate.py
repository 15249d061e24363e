"""The trusted process that runs the instructor's checks on a submission's answers.

It is started fresh for every submission (``python -I -B -X pycache_prefix=...``
running :func:`main`: isolated from the environment and the working
folder, and reading no byte-code cache that anyone else could have written),
never runs student code, and reads from stdin two lines of JSON:

1. ``{"lab_folder": ..., "checks": {grade_id: spec}, "timeout": seconds}``: it imports
   the check functions (the lab's folder is searched last, for check modules kept
   next to the lab) and answers ``{"ready": true}``;
2. ``{grade_id: payload}``: the answers each check cell of the submission handed
   over (see :mod:`.export`).

For every check it then writes one line ``{"grade_id", "outcome", "stdout",
"ename", "evalue"}`` to stdout, where ``outcome`` is ``passed``, ``error`` (the
check raised: ``ename``, ``evalue``), ``unanswerable`` (the answers could not be
handed to the check: ``evalue`` says why) or ``timeout``; and finally ``{"done": true}``.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import sys
from typing import Any

__all__ = ["TrustedChecks", "evaluate_check", "main"]


class _CheckTimeout(BaseException):
    """Raised in the check when it overruns its time (not an Exception, so checks cannot catch it)."""


def _on_alarm(_signum, _frame):
    raise _CheckTimeout()


#: Words of a numpydoc parameter type -> the coarse kind of value it asks for (see :func:`.answers.category`).
_DECLARED = (("control.", "system", "a python-control system"), ("transferfunction", "system", "a transfer function"),
             ("statespace", "system", "a state-space system"), ("lti", "system", "a python-control system"),
             ("callable", "function", "a function"), ("function", "function", "a function"),
             ("array", "array", "an array of numbers"), ("dict", "mapping", "a dict"),
             ("float", "number", "a number"), ("int", "number", "a number"))
#: Kinds of answer each declared kind cannot be (anything else is left to the check).
_CONFLICTS = {"function": {"number", "array", "system", "text", "none", "mapping", "other"},
              "system": {"number", "array", "function", "text", "none", "mapping"},
              "array": {"function", "system", "text", "none", "mapping", "other"},
              "number": {"function", "system", "text", "none", "mapping", "other"},
              "mapping": {"number", "array", "function", "system", "text", "none"}}


def _declared_parameters(check) -> dict[str, tuple[str, str, str]]:
    """Parameter name -> (kind, what it should be, its description), from the check's numpydoc docstring."""
    import inspect
    lines = (inspect.getdoc(check) or "").splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == "Parameters") + 2
    except StopIteration:
        return {}
    declared, names = {}, []
    for line in lines[start:]:
        if line and not line.startswith(" ") and " : " in line:
            names_text, kind_text = line.split(" : ", 1)
            names = [name.strip() for name in names_text.split(",")]
            kind = next(((kind, what) for word, kind, what in _DECLARED if word in kind_text.lower()), None)
            for name in names:
                if kind is not None:
                    declared[name] = (kind[0], kind[1], "")
        elif line.startswith(" ") and names:
            for name in names:
                if name in declared and not declared[name][2]:
                    declared[name] = (*declared[name][:2], line.strip())
        elif line.strip() and not line.startswith(" "):
            break
    return declared


def _kind_problems(check, spec: dict, payload: Any) -> list[str]:
    """Feedback for answers of another kind than the check declares: "`v1` should be ..., got a function"."""
    import inspect
    from .answers import category, describe, unpack
    try:
        tree, _ = unpack(payload)
        arguments = tree["arguments"]
        parameters = list(inspect.signature(check).parameters)
    except Exception:  # noqa: BLE001 - no better feedback then
        return []
    declared = _declared_parameters(check)
    problems = []
    for index, argument in enumerate(arguments):
        if not isinstance(argument, dict) or not argument.get("defined"):
            continue
        name = argument.get("name") or (parameters[index] if index < len(parameters) else None)
        if name not in declared:
            continue
        kind, what, description = declared[name]
        given = argument.get("value")
        if category(given) in _CONFLICTS.get(kind, ()):
            about = f" ({name}: {description[0].lower() + description[1:].rstrip('.')})" if description else ""
            problems.append(f"`{argument.get('source')}` should be {what}{about}, got {describe(given)}")
    return problems


def _rebuild(payload: Any) -> tuple[list, dict, list[str]]:
    from .answers import AnswerError, RecordedFunction, decode, unpack
    tree, arrays = unpack(payload)
    if not isinstance(tree, dict) or not isinstance(tree.get("arguments"), list):
        raise AnswerError("the answers are not in the grader's format")
    problems = [str(problem) for problem in tree.get("problems", []) if isinstance(problem, str)]
    calls = tree.get("calls") if isinstance(tree.get("calls"), dict) else {}
    values, keywords = [], {}
    for index, argument in enumerate(tree["arguments"]):
        if not isinstance(argument, dict) or not argument.get("defined"):
            continue
        encoded = argument.get("value")
        if isinstance(encoded, dict) and encoded.get("type") == "function":
            recorded = {}
            for pair in calls.get(str(index), []):
                if not (isinstance(pair, list) and len(pair) == 2 and isinstance(pair[0], str)
                        and isinstance(pair[1], dict)):
                    raise AnswerError("malformed recorded calls")
                key, outcome = pair
                if "value" in outcome:
                    recorded[key] = ("value", decode(outcome["value"], arrays))
                elif isinstance(outcome.get("raised"), list) and len(outcome["raised"]) == 2:
                    recorded[key] = ("raised", str(outcome["raised"][0]), str(outcome["raised"][1]))
            value = RecordedFunction(str(encoded.get("name", "function")), recorded)
        else:
            value = decode(encoded, arrays)
        if argument.get("name"):
            keywords[str(argument["name"])] = value
        else:
            values.append(value)
    return values, keywords, problems


def evaluate_check(check, spec: dict, payload: Any, timeout: float) -> dict:
    """Run one check on the answers of ``payload``; the result line (see the module's docstring)."""
    from .answers import AnswerError, NotRecorded
    result = {"grade_id": spec["grade_id"], "outcome": "passed", "stdout": "", "ename": "", "evalue": ""}
    if payload is None:
        return {**result, "outcome": "unanswerable", "evalue": "the check's answers were not handed over "
                "(the notebook stopped before the check)"}
    try:
        values, keywords, problems = _rebuild(payload)
    except (AnswerError, RecursionError, ValueError, TypeError) as error:
        return {**result, "outcome": "unanswerable", "evalue": f"the answers could not be read: {error}"}
    if problems:
        return {**result, "outcome": "unanswerable", "evalue": "; ".join(problems)}
    if len(values) != len(spec["args"]) or len(keywords) != len(spec["kwargs"]):
        return {**result, "outcome": "unanswerable", "evalue": "the answers handed over do not match the check"}
    output = io.StringIO()
    signal.setitimer(signal.ITIMER_REAL, timeout)
    try:
        with contextlib.redirect_stdout(output):
            check(*values, **keywords)
    except _CheckTimeout:
        result.update(outcome="timeout")
    except NotRecorded as error:
        result.update(outcome="unanswerable", evalue=str(error))
    except Exception as error:  # noqa: BLE001 - a failed check is a result
        result.update(outcome="error", ename=type(error).__name__, evalue=str(error))
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    result["stdout"] = output.getvalue()[-4000:]
    if result["outcome"] != "passed":
        kinds = _kind_problems(check, spec, payload)
        if kinds:
            result.update(outcome="unanswerable", evalue="; ".join(kinds))
    return result


def _send(line: dict) -> None:
    sys.stdout.write(json.dumps(line) + "\n")
    sys.stdout.flush()


def main() -> int:
    """Read the checks, then the answers, and write one result line per check."""
    sys.dont_write_bytecode = True
    setup = json.loads(sys.stdin.readline())
    sys.path.append(setup["lab_folder"])
    signal.signal(signal.SIGALRM, _on_alarm)
    from .checkcells import CheckCall, resolve_check
    checks = {}
    for grade_id, spec in setup["checks"].items():
        call = CheckCall(grade_id, spec["module"], spec["attribute"], tuple(spec["path"]), spec["function"])
        checks[grade_id] = resolve_check(call)
    _send({"ready": True})
    line = sys.stdin.readline()
    if not line:
        return 0
    answers = json.loads(line)
    for grade_id, spec in setup["checks"].items():
        _send(evaluate_check(checks[grade_id], spec, answers.get(grade_id), float(setup["timeout"])))
    _send({"done": True})
    return 0


class TrustedChecks:
    """The grader's side of one trusted process: start it early, hand it the answers, read the results.

    Parameters
    ----------
    lab_folder : Path
        The lab's folder (searched last for check modules kept next to the lab).
    calls : dict
        Grade id -> :class:`~course_lib.grading.checkcells.CheckCall`.
    timeout : float
        Seconds each check may run.

    The process starts at once and imports the checks while the submission runs.
    """

    def __init__(self, lab_folder, calls: dict, timeout: float):
        import dataclasses
        import subprocess
        import tempfile
        self.calls = calls
        self.timeout = timeout
        self._folder = tempfile.TemporaryDirectory(prefix="course-lab-checks-")
        setup = {"lab_folder": os.path.abspath(lab_folder), "timeout": timeout,
                 "checks": {grade_id: dataclasses.asdict(call) for grade_id, call in calls.items()}}
        self._errors = open(os.path.join(self._folder.name, "stderr.txt"), "w+", encoding="utf-8")
        self.process = subprocess.Popen(
            [sys.executable, "-I", "-B", "-X", f"pycache_prefix={self._folder.name}",
             "-c", "import sys; from course_lib.grading.evaluate import main; sys.exit(main())"],
            cwd=self._folder.name, env={**os.environ, "MPLBACKEND": "Agg"},  # a check that draws opens no window
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._errors, text=True, bufsize=1)
        self.process.stdin.write(json.dumps(setup) + "\n")
        self.process.stdin.flush()

    def results(self, answers: dict) -> dict[str, dict]:
        """Run every check on ``answers`` (grade id -> payload); grade id -> result line.

        Raises
        ------
        RuntimeError
            When the trusted process fails (it cannot import the checks, or dies).
        """
        import threading
        budget = 60.0 + (self.timeout + 5.0) * max(1, len(self.calls))
        timer = threading.Timer(budget, self.process.kill)
        timer.start()
        results: dict[str, dict] = {}
        try:
            ready = self.process.stdout.readline()
            if not ready.strip():
                raise RuntimeError("the grader's check process did not start: "
                                   + self._stderr())
            self.process.stdin.write(json.dumps(answers) + "\n")
            self.process.stdin.flush()
            for line in self.process.stdout:
                message = json.loads(line)
                if message.get("done"):
                    break
                results[message["grade_id"]] = message
        except (BrokenPipeError, json.JSONDecodeError) as error:
            raise RuntimeError(f"the grader's check process failed ({error}): "
                               + self._stderr()) from None
        finally:
            timer.cancel()
            self.close()
        for grade_id in self.calls:  # checks the process did not get to: it was stopped at its time budget
            results.setdefault(grade_id, {"grade_id": grade_id, "outcome": "timeout", "stdout": "",
                                          "ename": "", "evalue": ""})
        return results

    def _stderr(self) -> str:
        self._errors.flush()
        self._errors.seek(0)
        return self._errors.read()[-2000:].strip()

    def close(self) -> None:
        """End the process (if it still runs) and remove its folder."""
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()
        for stream in (self.process.stdin, self.process.stdout, self._errors):
            try:
                stream.close()
            except OSError:
                pass
        self._folder.cleanup()


if __name__ == "__main__":
    sys.exit(main())

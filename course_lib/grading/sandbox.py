"""The sandbox each submission runs in: bubblewrap, read-only everywhere but its scratch folder.

On Linux every submission's notebook run (pytest, nbval and the kernel) is
started under ``bwrap`` (Debian/Ubuntu package ``bubblewrap``) with

- a read-only view of the system (``/usr``, ``/etc``, ...), of the course
  environment (the Python installation, its packages and the course library) and
  of the submission's input folder (the notebook to run and the lab's data files);
  nothing else of the machine is visible: not the labs, not the other submissions,
  not the instructor's home;
- one writable place, a private scratch folder of limited size (a ``tmpfs`` of
  ``scratch_mb``), which is also its home, ``/tmp`` and the kernel's working folder;
- no network (``--unshare-net``) and its own process namespace (it cannot see or
  signal the grader; when the run ends, every process it started ends with it);
- a memory limit (the address space of each process) and a file-size limit.

:meth:`Sandbox.checked` proves at start that this works on this machine with a
real trial run (some containers forbid the namespaces it needs), rather than only
looking for the program.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["INBOX", "SCRATCH", "Sandbox", "SandboxUnavailable", "limits", "python_folders"]

#: Where the sandbox sees its input folder (read-only) and its scratch folder (writable).
INBOX = "/grading/in"
SCRATCH = "/grading/scratch"

_HOW_TO = ("Install bubblewrap (Debian/Ubuntu: apt-get install bubblewrap; Fedora: dnf install bubblewrap; "
           "Arch: pacman -S bubblewrap), or run the grader in a Linux container that allows user "
           "namespaces (e.g. docker run --security-opt seccomp=unconfined --security-opt apparmor=unconfined; "
           "on Ubuntu 24.04 hosts also sysctl kernel.apparmor_restrict_unprivileged_userns=0). On macOS or "
           "Windows, grade in such a Linux container. Only if you accept that the students' code runs with "
           "your rights, pass --no-sandbox.")

_TRIAL = r"""
import json, os, socket, sys
result = {"pid": os.getpid()}
try:
    import course_lib.checks, numpy, IPython, nbval, pytest
    result["imports"] = True
except Exception as error:
    result["imports"] = f"{type(error).__name__}: {error}"
library = os.path.dirname(course_lib.checks.__file__) if result["imports"] is True else sys.prefix
for name, folder in (("library", library), ("prefix", sys.prefix)):
    try:
        open(os.path.join(folder, ".course-lab-sandbox-trial"), "w").close()
        result[name + "_writable"] = True
    except OSError:
        result[name + "_writable"] = False
try:
    open(os.path.join(sys.argv[1], "trial"), "w").write("x")
    result["scratch_writable"] = True
except OSError as error:
    result["scratch_writable"] = str(error)
try:
    socket.create_connection(("192.0.2.1", 9), timeout=1).close()
    result["network"] = True
except OSError:
    result["network"] = False
print(json.dumps(result))
"""


class SandboxUnavailable(RuntimeError):
    """The sandbox cannot be used on this machine; the message says how to get one."""


def python_folders() -> list[Path]:
    """Folders the course environment's Python needs: installations, packages, the course library."""
    import course_lib
    folders = {Path(sys.prefix), Path(sys.base_prefix), Path(sys.exec_prefix), Path(sys.base_exec_prefix),
               Path(os.path.realpath(sys.executable)).parent.parent, Path(course_lib.__file__).resolve().parent}
    for key in ("stdlib", "platstdlib", "purelib", "platlib"):
        folders.add(Path(sysconfig.get_paths()[key]))
    for entry in os.environ.get("PYTHONPATH", "").split(os.pathsep):
        if entry and Path(entry).is_absolute():
            folders.add(Path(entry))
    existing = sorted({folder.resolve() for folder in folders if folder.is_dir()}, key=lambda path: len(path.parts))
    kept: list[Path] = []
    for folder in existing:  # a folder inside another one is bound with it
        if not any(folder.is_relative_to(parent) for parent in kept) and folder != Path("/"):
            kept.append(folder)
    return kept


def limits(memory_mb: int, file_mb: int):
    """A ``preexec_fn`` that sets the memory (address space), file size and core dump limits."""
    def apply() -> None:
        import resource
        for kind, value in ((resource.RLIMIT_AS, memory_mb * 2**20), (resource.RLIMIT_FSIZE, file_mb * 2**20),
                            (resource.RLIMIT_CORE, 0)):
            soft, hard = resource.getrlimit(kind)
            value = value if hard == resource.RLIM_INFINITY else min(value, hard)
            resource.setrlimit(kind, (value, hard))
    return apply


@dataclass(frozen=True)
class Sandbox:
    """How to start a command under bubblewrap.

    Attributes
    ----------
    bwrap : str
        The ``bwrap`` program.
    scratch_mb : int
        Size of the writable scratch folder, in MiB.
    memory_mb : int
        Address-space limit of each process in the sandbox, in MiB.
    folders : tuple of Path
        Folders bound read-only besides the system's (see :func:`python_folders`).
    """

    bwrap: str
    scratch_mb: int = 512
    memory_mb: int = 4096
    folders: tuple[Path, ...] = field(default_factory=tuple)

    def command(self, inbox: Path, argv: list[str], environment: dict[str, str]) -> list[str]:
        """The ``bwrap`` command line that runs ``argv`` with ``inbox`` visible (read-only) at :data:`INBOX`."""
        arguments = [self.bwrap, "--unshare-all", "--die-with-parent", "--new-session", "--cap-drop", "ALL"]
        for name in ("usr", "etc", "bin", "sbin", "lib", "lib32", "lib64", "libx32", "opt"):
            path = Path("/") / name
            if path.is_symlink():
                arguments += ["--symlink", os.readlink(path), str(path)]
            elif path.is_dir():
                arguments += ["--ro-bind", str(path), str(path)]
        fonts = Path("/var/cache/fontconfig")  # the system's font cache: figures draw without rebuilding it
        if fonts.is_dir():
            arguments += ["--ro-bind", str(fonts), str(fonts)]
        for folder in self.folders:
            if not folder.is_relative_to("/usr") and not folder.is_relative_to("/opt"):
                arguments += ["--ro-bind", str(folder), str(folder)]
        arguments += ["--proc", "/proc", "--dev", "/dev",
                      "--size", str(self.scratch_mb * 2**20), "--tmpfs", SCRATCH,
                      "--dir", f"{SCRATCH}/tmp", "--dir", f"{SCRATCH}/home", "--symlink", f"{SCRATCH}/tmp", "/tmp",
                      "--ro-bind", str(inbox), INBOX, "--chdir", SCRATCH, "--clearenv"]
        for name, value in sorted(environment.items()):
            arguments += ["--setenv", name, value]
        return arguments + ["--", *argv]

    def environment(self) -> dict[str, str]:
        """The environment variables inside the sandbox."""
        return sandbox_environment(SCRATCH)

    @classmethod
    def checked(cls, scratch_mb: int = 512, memory_mb: int = 4096) -> "Sandbox":
        """A sandbox proven to work by a trial run.

        Raises
        ------
        SandboxUnavailable
            When ``bwrap`` is missing, cannot start (namespaces forbidden), or the
            trial finds the sandbox leaky; the message says how to get a working one.
        """
        if not sys.platform.startswith("linux"):
            raise SandboxUnavailable(f"the sandbox needs Linux (this is {sys.platform}). {_HOW_TO}")
        program = shutil.which("bwrap")
        if program is None:
            raise SandboxUnavailable(f"bubblewrap (bwrap) is not installed. {_HOW_TO}")
        sandbox = cls(program, scratch_mb, memory_mb, tuple(python_folders()))
        empty = Path(os.environ.get("TMPDIR", "/tmp"))
        argv = [sys.executable, "-I", "-c", _TRIAL, SCRATCH]
        try:
            trial = subprocess.run(sandbox.command(empty, argv, sandbox.environment()), capture_output=True,
                                   text=True, timeout=120, stdin=subprocess.DEVNULL,
                                   preexec_fn=limits(memory_mb, scratch_mb))
        except (OSError, subprocess.TimeoutExpired) as error:
            raise SandboxUnavailable(f"the sandbox's trial run failed ({error}). {_HOW_TO}") from None
        try:
            result = json.loads(trial.stdout.strip().splitlines()[-1])
        except (IndexError, json.JSONDecodeError):
            reason = (trial.stderr.strip().splitlines() or ["no output"])[-1]
            raise SandboxUnavailable(f"bwrap is installed but cannot start a sandbox here ({reason}). "
                                     f"{_HOW_TO}") from None
        leaks = [what for what, bad in (
            ("the course environment cannot be imported in it", result.get("imports") is not True),
            ("the course library is writable in it", result.get("library_writable") is not False),
            ("the Python environment is writable in it", result.get("prefix_writable") is not False),
            ("its scratch folder is not writable", result.get("scratch_writable") is not True),
            ("it reaches the network", result.get("network") is not False)) if bad]
        if leaks:
            raise SandboxUnavailable(f"the sandbox's trial run found that {'; '.join(leaks)} "
                                     f"({result.get('imports')}). {_HOW_TO}")
        return sandbox


def sandbox_environment(scratch: str) -> dict[str, str]:
    """Environment variables of a run whose scratch folder is ``scratch``."""
    environment = {
        "PATH": os.pathsep.join([str(Path(sys.executable).parent), "/usr/local/bin", "/usr/bin", "/bin"]),
        "HOME": f"{scratch}/home", "TMPDIR": f"{scratch}/tmp", "LANG": "C.UTF-8",
        "PYTHONDONTWRITEBYTECODE": "1", "PYTEST_DISABLE_PLUGIN_AUTOLOAD": "1",
        "MPLCONFIGDIR": f"{scratch}/home/.matplotlib", "IPYTHONDIR": f"{scratch}/home/.ipython",
        "JUPYTER_RUNTIME_DIR": f"{scratch}/home/.jupyter-runtime", "JUPYTER_PLATFORM_DIRS": "1",
        "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
    }
    if os.environ.get("PYTHONPATH"):
        environment["PYTHONPATH"] = os.environ["PYTHONPATH"]
    return environment

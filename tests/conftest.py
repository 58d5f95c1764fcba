"""Shared fixtures: where the project is, and a strict build of the site made once per run."""

from __future__ import annotations

import contextlib
import fcntl
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import nbval.kernel
import pytest
from jupyter_client.manager import KernelManager
from traitlets import default

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
BOOK = ROOT / "book"
# The strict flags of `make book`: warnings are errors, nitpicky references, every page re-read.
STRICT = ["--builder", "html", "--all", "-W", "-n", "--keep-going"]


#: The folder of the notebook kernels' sockets, removed when the test process ends.
_SOCKETS = tempfile.TemporaryDirectory(prefix="kernels-")


class _SocketKernelManager(KernelManager):
    """A kernel manager whose kernel talks over Unix sockets in a fresh folder, not over TCP.

    Over TCP, a test process picks free ports for its notebook's kernel and the kernel binds
    them a moment later; a kernel started at the same moment by the other test process can
    take one in between, and the first then dies at start-up. Socket files in a folder of
    their own cannot be taken. The path is absolute: the kernel runs in the notebook's folder.
    """

    @default("transport")
    def _default_transport(self) -> str:
        return "ipc"

    @default("ip")
    def _default_ip(self) -> str:
        return str(Path(tempfile.mkdtemp(dir=_SOCKETS.name)) / "ipc")


# nbval starts each notebook's kernel through the KernelManager of its kernel module.
nbval.kernel.KernelManager = _SocketKernelManager


def jupyter_book(project: Path, *extra: str, timeout: float = 1500) -> subprocess.CompletedProcess:
    """Run `jupyter-book build` on a project folder and return the finished process."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.run(
        [str(BIN / "jupyter-book"), "build", str(project), *STRICT, *extra],
        cwd=project,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


@contextlib.contextmanager
def _exclusive(lock: Path):
    """Hold an exclusive lock on a file: test workers running at once build the site once."""
    lock.parent.mkdir(parents=True, exist_ok=True)
    with open(lock, "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


@pytest.fixture(scope="session")
def built_site() -> Path:
    """The project's site, built strictly into _build/html by `make book`.

    `make book` executes what the execution cache lacks and renders with the strict flags; it
    stamps the finished site with the hash of its sources, and does nothing when the stamp
    matches. So under `make test`, which builds first, every test shares that one build.
    """
    with _exclusive(ROOT / "_build" / ".site.lock"):
        result = subprocess.run(
            ["make", "--no-print-directory", "book"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=1800,
        )
    if result.returncode != 0:
        pytest.fail(
            "strict site build failed:\n" + result.stdout[-6000:] + "\n" + result.stderr[-4000:]
        )
    html = ROOT / "_build" / "html"
    assert (html / "index.html").is_file() and (html / ".source-hash").is_file()
    return html


@pytest.fixture(scope="session")
def site_walk(built_site):
    """The walk of the built site at a size (tests/site_walk.py), made once per test process.

    Call it with "desktop" or "phone"; a test that does carries that size's ``xdist_group``
    (``site_walk.on`` or ``site_walk.walk_group``), so that one process makes each walk.
    """
    import site_walk as walks

    made: dict[str, dict] = {}

    def get(size: str) -> dict:
        if size not in made:
            made[size] = walks.walk(built_site, size)
        return made[size]

    return get


def pytest_collection_modifyitems(items):
    """Run a file's tests in one process, unless a test names its own group.

    Under pytest-xdist's --dist=loadgroup this does what --dist=loadfile does (nbval runs a
    notebook's cells in order, in one kernel), except for the tests of a site walk's size:
    they share the process that has made that walk.
    """
    for item in items:
        if item.get_closest_marker("xdist_group") is None:
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))


def make(target: str, lock: str, timeout: float = 1800) -> subprocess.CompletedProcess:
    """`make <target>` under an exclusive lock: test workers running at once build it once."""
    with _exclusive(ROOT / "_build" / f".{lock}.lock"):
        return subprocess.run(
            ["make", "--no-print-directory", target],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=timeout,
        )


@pytest.fixture(scope="session")
def student_site(built_site) -> Path:
    """The student edition (`make student`), after the full site so that it reuses the cache.

    Like `make book`, `make student` stamps its site and does nothing while the stamp matches.
    """
    result = make("student", "student")
    if result.returncode != 0:
        pytest.fail("make student failed:\n" + result.stdout[-4000:] + result.stderr[-3000:])
    html = ROOT / "_build" / "student" / "_build" / "html"
    assert (html / "index.html").is_file() and (html / ".source-hash").is_file()
    return html


def editions_module():
    """book/_ext/editions.py, the module that makes the editions (not a package: loaded by path)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("editions", BOOK / "_ext" / "editions.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def kit(built_site, student_site) -> Path:
    """`make kit`: _build/kit/lagrangian-formalism-notebooks.zip (and it is on both sites)."""
    result = make("kit", "kit")
    if result.returncode != 0:
        pytest.fail("make kit failed:\n" + result.stdout[-4000:] + result.stderr[-3000:])
    path = ROOT / "_build" / "kit" / "lagrangian-formalism-notebooks.zip"
    print(f"\nkit: {path.stat().st_size / 1e6:.2f} MB")
    return path


@pytest.fixture
def generate_calls(monkeypatch) -> list:
    """Counts code generations of System models: one entry per call of numerics.generate."""
    import lagrange_lib.numerics as numerics

    calls = []
    original = numerics.generate

    def counting(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr("lagrange_lib.system.generate", counting)
    return calls

"""Execute the book's notebooks in parallel into the execution cache that the build reads.

    python book/_ext/execute.py [--jobs N] [--cache PATH]
    python book/_ext/execute.py --source-hash          (print the digest of the book's sources)
    python book/_ext/execute.py --stamp _build/html    (record it beside a finished build)

Jupyter Book 1 executes the notebooks of a ``cache``-mode build one after another while it
reads them. Here every notebook of the table of contents whose code has no cached result is
executed first, ``N`` at a time (default: the number of processors), with the settings of
``_config.yml`` (timeout, working directory, errors not allowed), and its outputs are stored
in the same jupyter-cache, keyed the same way (the code cells and the kernel). The build then
only renders. The cache is also keyed on the library: when any file of ``lagrange_lib``
changes, the cache is emptied, because a notebook's outputs depend on the library it calls.

A notebook that raises is reported with its traceback and the script exits with status 1, so
``make book`` stops (the build would fail on it too).

The *source hash* digests everything a build reads (the pages, the configuration, the table of
contents, the library) and the build flags. ``make book`` writes it into the finished site only
after a successful strict build; a site whose stamp matches the sources is up to date, so an
unchanged ``make book`` does nothing and the test suite reuses the site instead of building it
again. A failed build writes no stamp, so the next one builds again.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parents[2]
LIBRARY_KEY = "lagrange_lib.sha256"
STAMP = ".source-hash"
#: What a build reads, besides the library.
SOURCES = ("_config.yml", "_toc.yml", "book")


def toc_notebooks() -> list[Path]:
    """Every notebook named in _toc.yml, in its order."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    found = [toc["root"]]

    def walk(node):
        if isinstance(node, dict):
            if "file" in node:
                found.append(node["file"])
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk({k: v for k, v in toc.items() if k != "root"})
    return [ROOT / f"{entry}.ipynb" for entry in found if (ROOT / f"{entry}.ipynb").is_file()]


def library_hash() -> str:
    """A digest of every source file of the library (names and contents).

    The Python modules, and the live views' runtime (``static/*.js``), which a live view's
    output carries and the site serves.
    """
    digest = hashlib.sha256()
    library = ROOT / "lagrange_lib"
    for path in sorted([*library.rglob("*.py"), *library.glob("static/*.js")]):
        digest.update(str(path.relative_to(ROOT)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def source_hash(flags: str = "") -> str:
    """A digest of what a build reads: pages, configuration, table of contents, library, flags."""
    digest = hashlib.sha256(flags.encode())
    files = []
    for name in SOURCES:
        path = ROOT / name
        files += [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
    for path in files:
        parts = path.relative_to(ROOT).parts
        if "_build" in parts or ".ipynb_checkpoints" in parts or "__pycache__" in parts:
            continue
        digest.update(str(path.relative_to(ROOT)).encode())
        digest.update(path.read_bytes())
    digest.update(library_hash().encode())
    return digest.hexdigest()


def _execute(path: str, timeout: int) -> tuple[str, dict | None, str | None, float]:
    """Run one notebook in its own folder (a worker process): (path, notebook, error, seconds).

    The kernel talks over Unix sockets (``ipc``) in a folder of its own, not over TCP. Over
    TCP each worker picks free ports for its kernel and the kernel binds them a moment later;
    a kernel started at the same moment by another worker can take one of them in between,
    and then dies at start-up ("Kernel died before replying to kernel_info"). No other kernel
    can take a socket file in a fresh folder. The path is absolute because the kernel runs in
    the notebook's folder and this process does not.
    """
    from jupyter_cache.executors.utils import single_nb_execution
    from traitlets.config import Config

    nb = nbformat.read(path, as_version=4)
    with tempfile.TemporaryDirectory(prefix="kernel-") as sockets:
        sockets_config = {"transport": "ipc", "ip": str(Path(sockets) / "ipc")}
        result = single_nb_execution(
            nb,
            cwd=str(Path(path).parent),
            allow_errors=False,
            timeout=timeout,
            meta_override=True,
            config=Config({"KernelManager": sockets_config}),
        )
    if result.err is not None:
        return path, None, result.exc_string or repr(result.err), result.time
    return path, nb, None, result.time


def main() -> int:
    """Execute what the cache lacks (or print or write the source hash); the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--cache", type=Path, default=None)
    parser.add_argument("--flags", default="", help="the build flags, part of the source hash")
    parser.add_argument("--source-hash", action="store_true", help="print the source hash")
    parser.add_argument("--stamp", type=Path, help="write the source hash into this site")
    args = parser.parse_args()
    if args.source_hash:
        print(source_hash(args.flags))
        return 0
    if args.stamp:
        (args.stamp / STAMP).write_text(source_hash(args.flags))
        return 0

    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    execute = config.get("execute", {})
    cache_path = args.cache or Path(execute.get("cache") or ROOT / "_build" / ".jupyter_cache")
    timeout = int(execute.get("timeout", 300))
    cache = get_cache(str(cache_path))

    key_file = Path(cache_path) / LIBRARY_KEY
    key = library_hash()
    if not key_file.is_file() or key_file.read_text() != key:
        cache.clear_cache()
        key_file.parent.mkdir(parents=True, exist_ok=True)
        key_file.write_text(key)

    pending = []
    for path in toc_notebooks():
        nb = nbformat.read(path, as_version=4)
        try:
            cache.match_cache_notebook(nb)
        except KeyError:
            pending.append(str(path))
    print(f"{len(pending)} notebook(s) to execute, {args.jobs} at a time")
    start, failed = time.perf_counter(), []
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(_execute, path, timeout) for path in pending]
        for future in as_completed(futures):
            path, nb, error, seconds = future.result()
            name = Path(path).relative_to(ROOT)
            if error is not None:
                failed.append(name)
                print(f"FAILED {name} after {seconds:.1f} s:\n{error}", file=sys.stderr)
                continue
            record = cache.add_nb_to_project(path)
            cache.cache_notebook_bundle(
                CacheBundleIn(nb, record.uri, data={"execution_seconds": seconds}),
                check_validity=False,
                overwrite=True,
            )
            print(f"  {seconds:6.1f} s  {name}")
    print(f"executed in {time.perf_counter() - start:.1f} s")
    if failed:
        print(f"{len(failed)} notebook(s) failed: {', '.join(map(str, failed))}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

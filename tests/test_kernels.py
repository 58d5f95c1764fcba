"""The notebook kernels of the build and of nbval talk over Unix sockets, not TCP ports.

Two kernels started at the same moment by two processes can pick the same free TCP port, and
one of them then dies at start-up; see ``_execute`` in book/_ext/execute.py and
``_SocketKernelManager`` in conftest.py.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import nbformat
import nbval.kernel

from conftest import ROOT

#: A cell that fails unless its kernel's connection is over Unix sockets outside its folder.
CHECK_TRANSPORT = """\
import json, os
from ipykernel.connect import get_connection_info
info = json.loads(get_connection_info())
assert info["transport"] == "ipc", info
assert os.path.isabs(info["ip"]) and not info["ip"].startswith(os.getcwd()), info
"""


def _executor():
    spec = importlib.util.spec_from_file_location("execute", ROOT / "book" / "_ext" / "execute.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _notebook(folder: Path, *cells: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    path = folder / "check.ipynb"
    nbformat.write(nb, path)
    return path


def test_the_build_executes_notebooks_over_unix_sockets_in_their_folder(tmp_path):
    path = _notebook(tmp_path / "pages", CHECK_TRANSPORT, "print(os.getcwd())")
    _, nb, error, _ = _executor()._execute(str(path), 60)
    assert error is None, error
    assert nb.cells[1].outputs[0]["text"].strip() == str(path.parent)


def test_the_build_reports_a_failing_notebook_with_its_traceback(tmp_path):
    path = _notebook(tmp_path, "raise ValueError('the bead left its wire')")
    _, nb, error, _ = _executor()._execute(str(path), 60)
    assert nb is None and "the bead left its wire" in error


def test_nbval_starts_its_kernels_over_unix_sockets(tmp_path):
    kernel = nbval.kernel.RunningKernel(nbval.kernel.CURRENT_ENV_KERNEL_NAME, cwd=str(tmp_path))
    try:
        assert kernel.km.transport == "ipc"
        socket_folder = Path(kernel.km.ip).parent
        assert socket_folder.is_absolute() and tmp_path not in socket_folder.parents
        reply = kernel.kc.execute_interactive(CHECK_TRANSPORT, timeout=30)
        assert reply["content"]["status"] == "ok", reply["content"]
    finally:
        kernel.stop()

"""book/_ext/venvs.py: a virtual environment of any name in the source tree is not read."""

from __future__ import annotations

import importlib.util
import io
import sys
from pathlib import Path

import pytest

EXT_DIR = Path(__file__).resolve().parents[1] / "book" / "_ext"


@pytest.fixture(scope="module")
def venvs():
    spec = importlib.util.spec_from_file_location("venvs", EXT_DIR / "venvs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _tree(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


def test_find_venvs_by_marker_not_by_name(venvs, tmp_path):
    _tree(tmp_path, {
        "venv/pyvenv.cfg": "home = /usr/bin\n",
        "venv/lib/site/inner/pyvenv.cfg": "",  # inside a venv: not searched
        ".venv-3.12/pyvenv.cfg": "",
        "my env/pyvenv.cfg": "",
        "tools/envs/ci/pyvenv.cfg": "",
        "env/README.md": "# not a virtual environment: no pyvenv.cfg\n",
        "book/intro.md": "# Intro\n",
        "pyvenv.cfg": "",  # the source directory itself is never excluded
    })
    assert venvs.find_venvs(tmp_path) == [".venv-3.12", "my env", "tools/envs/ci", "venv"]


def test_find_venvs_refuses_a_file(venvs, tmp_path):
    path = tmp_path / "conf.py"
    path.write_text("")
    with pytest.raises(NotADirectoryError, match="srcdir must be a directory"):
        venvs.find_venvs(path)


@pytest.mark.parametrize("use_extension", [True, False])
def test_sphinx_build_ignores_a_venv(use_extension, tmp_path):
    """With the extension, a broken document inside a venv does not warn; without it, it does."""
    from sphinx.application import Sphinx

    src = _tree(tmp_path / "src", {
        "conf.py": f"extensions = {['venvs'] if use_extension else []!r}\n",
        "index.rst": "Index\n=====\n\nText.\n",
        "some-env/pyvenv.cfg": "home = /usr/bin\n",
        "some-env/lib/python3/site-packages/pkg/README.rst": "Title\n===\n\n:ref:`missing-label`\n",
    })
    warnings = io.StringIO()
    sys.path.insert(0, str(EXT_DIR))
    try:
        app = Sphinx(str(src), str(src), str(tmp_path / "out"), str(tmp_path / "doctrees"), "html",
                     status=None, warning=warnings, freshenv=True)
        app.build()
    finally:
        sys.path.remove(str(EXT_DIR))
    text = warnings.getvalue()
    if use_extension:
        assert text == ""
        assert "some-env" in app.config.exclude_patterns
    else:
        assert "some-env" in text  # the document in the venv was read and warned

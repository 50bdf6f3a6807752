"""Models the test modules share, as fixtures.

* ``cantilever``: a builder of small cantilever beams (analytic checks of the elements, the
  plant, the virtual lab);
* ``scenario``: the book's :class:`ssclib.study.Scenario` (its results are computed once for the
  session, in the study's one cache);
* ``models``: its laboratory plants with the paper's zero higher-mode damping;
* ``book_site``: the book built once per session into a temporary folder (its
  ``_build/html``), shared by the tests of the built book (``test_book_offline.py``,
  ``test_book_html.py``); ``SSCLIB_BOOK_HTML=path/to/_build/html`` checks an existing build
  instead;
* ``processes_with``: the ids of the processes whose environment carries
  ``SSCLIB_TEST_MARK=<marker>`` (the stray-worker checks of the SIGTERM tests).
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ssclib.core import Assembler, Structure, beam_element
from ssclib import study
from ssclib.study import Scenario


def build_cantilever(n=4, L=3.0, EI=2.0, rho=0.4, tip_mass=0.3, spring=None):
    """Cantilever beam (clamped at node 0) with a tip mass and, optionally, a grounded spring
    at mid-span; DOF ``w1, t1, ..., wn, tn``."""
    asm = Assembler()
    for i in range(1, n + 1):
        asm.add_dof(f"w{i}")
        asm.add_dof(f"t{i}")
    h = L / n
    for e in range(n):
        k, m = beam_element(h, EI, rho)
        lab = [None, None] if e == 0 else [f"w{e}", f"t{e}"]
        asm.add(lab + [f"w{e + 1}", f"t{e + 1}"], k, m)
    asm.add_mass(f"w{n}", tip_mass)
    if spring is not None:
        asm.add_spring(f"w{n // 2}", None, spring)
    return Structure(asm.M, asm.K, tuple(asm.labels))


@pytest.fixture(scope="session")
def cantilever():
    """The builder :func:`build_cantilever` (call it with the beam's data)."""
    return build_cantilever


@pytest.fixture(scope="session")
def models(scenario):
    """The lab plants of the paper (zero damping in modes 7-19)."""
    return study.lab.models(scenario, 0.0)


def _jupyter_book() -> str:
    local = Path(sys.executable).with_name("jupyter-book")
    found = str(local) if local.exists() else shutil.which("jupyter-book")
    if found is None:
        pytest.fail("jupyter-book is not installed (pip install -r environment.txt)")
    return found


@pytest.fixture(scope="session")
def book_site(tmp_path_factory) -> Path:
    """The built book's ``_build/html``: built from the repository into a temporary folder
    (``jupyter-book build``, the chapters not re-executed, about 20-45 s), once per session;
    or the folder ``SSCLIB_BOOK_HTML`` names, if set."""
    given = os.environ.get("SSCLIB_BOOK_HTML")
    if given:
        html_dir = Path(given)
        if not (html_dir / "book" / "intro.html").is_file():
            pytest.fail(f"SSCLIB_BOOK_HTML={given!r} is not a built book's _build/html "
                        "(it has no book/intro.html).")
        return html_dir
    root = Path(__file__).resolve().parents[1]
    out = tmp_path_factory.mktemp("book")
    proc = subprocess.run([_jupyter_book(), "build", str(root), "--path-output", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    html_dir = out / "_build" / "html"
    assert (html_dir / "book" / "intro.html").is_file()
    return html_dir


def find_marked_processes(marker, exclude=()):
    """Ids of the running processes whose environment holds ``SSCLIB_TEST_MARK=marker``."""
    found = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit() and int(d.name) not in exclude:
            try:
                if f"SSCLIB_TEST_MARK={marker}".encode() in (d / "environ").read_bytes().split(b"\0"):
                    found.append(int(d.name))
            except OSError:
                continue
    return found


@pytest.fixture
def processes_with():
    """:func:`find_marked_processes`, for the tests that look for stray worker processes."""
    return find_marked_processes


@pytest.fixture(scope="session")
def scenario():
    """The book's scenario (:class:`ssclib.study.Scenario`); its results are cached once for the
    session in the study's one cache."""
    return Scenario()

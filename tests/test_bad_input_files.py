"""Bad files and signals: Matrix Market input and output, the ensemble's member files and its
lock, SIGTERM of the commands. Each case ends in a specific error that names the file or the
argument (or, for the commands, a one-line message and the documented exit code)."""

from __future__ import annotations

import contextlib
import errno
import gzip
import os

import numpy as np
import pytest
import scipy.sparse as sp

from ssclib.core.sparse import SparseStructure
from ssclib.model.grid import space_grid

BANNER = "%%MatrixMarket matrix coordinate real symmetric\n"
GOOD_M = BANNER + "2 2 2\n1 1 1.0\n2 2 1.0\n"


def _mm(tmp_path, text, name="K.mtx", gz=False):
    p = tmp_path / (name + (".gz" if gz else ""))
    data = text.encode() if isinstance(text, str) else text
    p.write_bytes(gzip.compress(data) if gz else data)
    return p


def _read(tmp_path, k_text, m_text=None, gz=False):
    if m_text is None:  # a unit mass matrix of K's size
        n = 3 if isinstance(k_text, str) and k_text[len(BANNER):].startswith("3 3") else 2
        m_text = BANNER + f"{n} {n} {n}\n" + "".join(f"{i} {i} 1.0\n" for i in range(1, n + 1))
    return SparseStructure.from_matrix_market(_mm(tmp_path, m_text, "M.mtx", gz), _mm(tmp_path, k_text, "K.mtx", gz))


# ------------------------------------------------------------------ Matrix Market: reading


def test_symmetric_file_by_the_format_rule(tmp_path):
    # one triangle stored: the coupling appears once in each triangle of the matrix
    s = _read(tmp_path, BANNER + "2 2 3\n1 1 2.0\n2 1 -1.0\n2 2 2.0\n")
    assert s.K.toarray().tolist() == [[2.0, -1.0], [-1.0, 2.0]]
    # the upper triangle alone is read the same
    s = _read(tmp_path, BANNER + "2 2 3\n1 1 2.0\n1 2 -1.0\n2 2 2.0\n")
    assert s.K.toarray().tolist() == [[2.0, -1.0], [-1.0, 2.0]]


@pytest.mark.parametrize("gz", [False, True])
@pytest.mark.parametrize("text, match", [
    (BANNER + "3 3 5\n1 1 2.0\n2 1 -1.0\n1 2 -1.0\n2 2 2.0\n3 3 1.0\n", r"lists both \(2, 1\) and \(1, 2\).*doubled"),
    (BANNER + "3 3 3\n1 1 2.0\n1 1 2.0\n2 2 2.0\n", r"lists the entry \(1, 1\) twice"),
    ("%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2.0\n1 1 2.0\n2 2 2.0\n", "twice"),
    ("%%MatrixMarket matrix coordinate complex symmetric\n2 2 2\n1 1 1.0 1.0\n2 2 1.0 0.0\n", "complex"),
    ("%%MatrixMarket matrix coordinate pattern symmetric\n2 2 2\n1 1\n2 2\n", "pattern"),
    ("%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n2 1 1.0\n", "skew-symmetric"),
    ("%%MatrixMarket matrix coordinate real hermitian\n2 2 1\n2 1 1.0\n", "hermitian"),
    ("%%MatrixMarket matrix coordinate integer general\n2 2 2\n1 1 1.5\n2 2 1\n", "whole numbers"),
    ("%%MatrixMarket tensor coordinate real general\n2 2 2\n1 1 1\n2 2 1\n", "banner"),
    ("%%MatrixMarket matrix coordinate real\n2 2 2\n1 1 1\n2 2 1\n", "banner"),
    (BANNER + "2 3 2\n1 1 1\n2 2 1\n", "square"),
    (BANNER + "0 0 0\n", "at least one degree"),
    (BANNER + "2 2\n1 1 1\n2 2 1\n", "size line"),
    (BANNER + "two 2 2\n1 1 1\n2 2 1\n", "size line"),
    (BANNER + "2 2 -1\n", "size line"),
    (BANNER, "no size line"),
    (BANNER + "2 2 3\n1 1 1\n2 2 1\n", "truncated"),
    (BANNER + "2 2 2\n1 1 1\n2 2 1\n2 1 1\n", "garbled"),
    (BANNER + "2 2 2\n1 1 1 7\n2 2 1\n", "garbled"),
    (BANNER + "2 2 2\n1 1 abc\n2 2 1\n", "not a readable"),
    (BANNER + "2 2 2\n1 1 1\n3 3 1\n", "not a readable"),
    (BANNER + "2 2 9\n" + "1 1 1\n" * 9, "more than a symmetric 2 x 2"),
    ("", "empty"),
    ("\n\n  \n", "empty"),
    ("hello world\n", "not a readable Matrix Market file"),
    (b"\x00\x01\x02\xff\xfe binary", "not a readable Matrix Market file"),
])
def test_bad_stiffness_files_are_named(tmp_path, text, match, gz):
    with pytest.raises(ValueError, match=match) as info:
        _read(tmp_path, text, gz=gz)
    msg = str(info.value)
    assert "K_file" in msg and "K.mtx" in msg and len(msg) < 400


def test_huge_declared_size_refused_at_once(tmp_path):
    import time

    huge = BANNER + "2000000000 2000000000 1\n1 1 1.0\n"
    t = time.perf_counter()
    with pytest.raises(ValueError, match="M_file.*2000000000 rows but only 1 entries"):
        SparseStructure.from_matrix_market(_mm(tmp_path, huge, "M.mtx"), _mm(tmp_path, huge, "K.mtx"))
    # M may be right and K declare another size
    with pytest.raises(ValueError, match="K_file.*2000000000 x 2000000000"):
        _read(tmp_path, huge)
    # a size the memory cannot hold, with as many entries declared as needed
    big = BANNER + "1900000000 1900000000 1900000000\n1 1 1.0\n"
    with pytest.raises(ValueError, match="GiB|truncated"):
        SparseStructure.from_matrix_market(_mm(tmp_path, big, "M.mtx"), _mm(tmp_path, big, "K.mtx"))
    with pytest.raises(ValueError, match="GiB|truncated"):
        SparseStructure.from_matrix_market(_mm(tmp_path, big, "M.mtx", gz=True), _mm(tmp_path, big, "K.mtx", gz=True))
    assert time.perf_counter() - t < 5.0


def test_missing_folder_and_unreadable_files_named(tmp_path):
    m = _mm(tmp_path, GOOD_M, "M.mtx")
    with pytest.raises(FileNotFoundError, match="K_file.*nope.mtx"):
        SparseStructure.from_matrix_market(m, tmp_path / "nope.mtx")
    with pytest.raises(FileNotFoundError, match="M_file"):
        SparseStructure.from_matrix_market(tmp_path / "nope.mtx", m)
    with pytest.raises(IsADirectoryError, match="K_file.*folder"):
        SparseStructure.from_matrix_market(m, tmp_path)
    with pytest.raises(TypeError, match="K_file must be a file path"):
        SparseStructure.from_matrix_market(m, 3)
    with pytest.raises(ValueError, match="K_file is empty"):
        SparseStructure.from_matrix_market(m, "")
    bad_gz = tmp_path / "bad.mtx.gz"
    bad_gz.write_bytes(gzip.compress(GOOD_M.encode())[:-12])
    with pytest.raises(ValueError, match="K_file.*damaged gzip"):
        SparseStructure.from_matrix_market(m, bad_gz)
    with pytest.raises(TypeError, match="info"):
        SparseStructure.from_matrix_market(m, m, info=[1])


def test_sizes_of_M_and_K_must_agree(tmp_path):
    with pytest.raises(ValueError, match="is 2 x 2 but K_file .* is 3 x 3"):
        _read(tmp_path, BANNER + "3 3 3\n1 1 1\n2 2 1\n3 3 1\n", m_text=GOOD_M)


def test_array_format_still_read(tmp_path):
    s = _read(tmp_path, "%%MatrixMarket matrix array real symmetric\n2 2\n2.0\n-1.0\n2.0\n")
    assert s.K.toarray().tolist() == [[2.0, -1.0], [-1.0, 2.0]]
    with pytest.raises(ValueError, match="garbled"):
        _read(tmp_path, "%%MatrixMarket matrix array real symmetric\n2 2\n2.0\n-1.0\n")


# ------------------------------------------------------------------ Matrix Market: writing


def _structure():
    return space_grid(2, 1)


def test_write_into_missing_folder_raises(tmp_path):
    s = _structure()
    with pytest.raises(FileNotFoundError, match="M_file.*does not exist"):
        s.to_matrix_market(tmp_path / "none" / "M.mtx", tmp_path / "K.mtx")
    assert not (tmp_path / "K.mtx").exists()
    with pytest.raises(IsADirectoryError, match="K_file"):
        s.to_matrix_market(tmp_path / "M.mtx", tmp_path)
    with pytest.raises(ValueError, match="same file"):
        s.to_matrix_market(tmp_path / "M.mtx", str(tmp_path / "M.mtx"))
    with pytest.raises(TypeError, match="M_file"):
        s.to_matrix_market(None, tmp_path / "K.mtx")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("suffix", [".mtx", ".mtx.gz"])
def test_full_disk_leaves_the_good_files(tmp_path, monkeypatch, suffix):
    s = _structure()
    m, k = tmp_path / f"M{suffix}", tmp_path / f"K{suffix}"
    s.to_matrix_market(m, k)
    good = m.read_bytes(), k.read_bytes()
    calls = []
    real_fsync = os.fsync

    def full(fd):  # the second file's data do not fit
        calls.append(fd)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_fsync(fd)

    monkeypatch.setattr(os, "fsync", full)
    other = space_grid(2, 2) if suffix else s
    with pytest.raises(OSError, match="K_file: cannot write .*No space left"):
        other.to_matrix_market(m, k)
    monkeypatch.undo()
    assert (m.read_bytes(), k.read_bytes()) == good  # neither replaced
    assert sorted(os.listdir(tmp_path)) == sorted([m.name, k.name])  # no temporary file left
    back = SparseStructure.from_matrix_market(m, k)
    assert (back.K != s.K).nnz == 0


def test_write_failure_in_the_write_itself(tmp_path, monkeypatch):
    import ssclib.fileio as fileio

    s = _structure()
    real_open = fileio.open if hasattr(fileio, "open") else open

    class Full:
        def __init__(self, *a, **k):
            self.f = real_open(*a, **k)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.f.close()

        def write(self, data):
            self.f.write(data[: len(data) // 2])
            raise OSError(errno.ENOSPC, "No space left on device")

        def __getattr__(self, name):
            return getattr(self.f, name)

    monkeypatch.setattr(fileio, "open", Full, raising=False)
    with pytest.raises(OSError, match="M_file.*No space left"):
        s.to_matrix_market(tmp_path / "M.mtx", tmp_path / "K.mtx")
    assert os.listdir(tmp_path) == []


def test_written_files_round_trip_and_are_symmetric_lower(tmp_path):
    s = _structure()
    s.to_matrix_market(tmp_path / "M.mtx", tmp_path / "K.mtx")
    text = (tmp_path / "K.mtx").read_text()
    assert text.startswith("%%MatrixMarket matrix coordinate real symmetric")
    back = SparseStructure.from_matrix_market(tmp_path / "M.mtx", tmp_path / "K.mtx", s.dof_labels)
    assert (back.K != s.K).nnz == 0 and (back.M != s.M).nnz == 0
    assert abs(sp.triu(back.K, 1)).sum() > 0 and np.allclose(back.K.toarray(), back.K.toarray().T)


# ------------------------------------------------------------------ the ensemble's member files

import ssclib.study.ensemble as E  # noqa: E402
from ssclib.study import ensemble_files, ensemble_results, ensemble_targets  # noqa: E402
from ssclib.cli.main import main  # noqa: E402

computed: list = []


def quick_member(index, seed):
    """A member computed in no time: member 1 fails; the quantity grows with the index."""
    computed.append(index)
    return {"member": index, "seed": seed, "status": "failed" if index == 1 else "ok",
            "reason": "fit: RuntimeError: no start converged" if index == 1 else "", "seconds": 0.01,
            "fit cost": 0.01, "fit nfev": 3, "lab E_steel": 3.0e7 + index, "table2 LQR mode 1": 0.6 + 0.01 * index}


def other_member(index, seed):
    return quick_member(index, seed)


def _run(out, n=3, **kw):
    computed.clear()
    kw = {"compute": quick_member, "n_jobs": 1, "progress": False, "reference": False, **kw}
    return E.run_ensemble(out, n=n, **kw)


def _damage(path, how):
    text = path.read_text()
    header, row = text.splitlines()[:2]
    cells = row.split(",")
    cols = header.split(",")
    if how == "cut":
        path.write_text(text[: len(header) + 1 + len(row) // 2])
    elif how == "renamed column":
        path.write_text(header.replace("fit cost", "fit_cost") + "\n" + row + "\n")
    elif how.startswith("set "):
        col, value = how[4:].split("=")
        cells[cols.index(col)] = value
        path.write_text(header + "\n" + ",".join(cells) + "\n")
    elif how == "empty":
        path.write_bytes(b"")
    elif how == "binary":
        path.write_bytes(bytes(range(256)) * 4)
    elif how == "garbled":
        path.write_text("}{ not, a\n member \" file\n\n,,,\n")
    elif how == "two rows":
        path.write_text(text + row + "\n")
    elif how == "header only":
        path.write_text(header + "\n")
    elif how == "folder":
        path.unlink()
        path.mkdir()


@pytest.mark.parametrize("how, why", [
    ("cut", "fields for"),
    ("set fit cost=", "converged member without a value of 'fit cost'"),
    ("set lab E_steel=", "without a value of 'lab E_steel'"),
    ("set table2 LQR mode 1=abc", "'table2 LQR mode 1' is 'abc', not a number"),
    ("set seconds=1e", "not a number"),
    ("set status=maybe", "status is 'maybe', not one of ok, failed"),
    ("set member=7", "holds member 7, not 2"),
    ("set member=two", "not a whole number"),
    ("set seed=5", "member of seed 5, not 1990"),
    ("set reason=oops", "converged member with a failure reason"),
    ("empty", "it is empty"),
    ("binary", "not text"),
    ("garbled", "columns do not begin|rows under its header"),
    ("two rows", "2 rows under its header"),
    ("header only", "0 rows under its header"),
    ("folder", "not a regular file"),
    ("renamed column", "columns differ from those of the other members"),
])
def test_an_invalid_member_file_is_named_moved_aside_and_recomputed(tmp_path, how, why):
    _run(tmp_path)
    good = (tmp_path / "ensemble.csv").read_bytes()
    target = tmp_path / "members" / "member-0002.csv"
    _damage(target, how)
    with pytest.warns(ensemble_files.MemberFileWarning, match=f"member-0002.csv is invalid: .*({why})") as record:
        ens = _run(tmp_path)
    assert computed == [2]  # recomputed, the others kept
    assert len(str(record[0].message)) < 400
    assert (tmp_path / "members" / "member-0002.csv.invalid").exists()
    assert ens.members["member"].tolist() == [0, 1, 2] and (tmp_path / "ensemble.csv").read_bytes() == good
    with pytest.warns(ensemble_files.MemberFileWarning):  # a second damaged copy goes beside the first
        _damage(target, "empty")
        _run(tmp_path)
    assert (tmp_path / "members" / "member-0002.csv.invalid.1").exists()


def test_a_failed_member_without_reason_is_invalid(tmp_path):
    _run(tmp_path)
    _damage(tmp_path / "members" / "member-0001.csv", "set reason=")
    with pytest.warns(ensemble_files.MemberFileWarning, match="member-0001.csv is invalid: it is a failed member without a reason"):
        _run(tmp_path)
    assert computed == [1]


def test_a_folder_of_another_seed_is_refused_not_moved(tmp_path, capsys):
    _run(tmp_path, seed=3)
    with pytest.raises(ValueError, match="give --seed 3"):
        _run(tmp_path)
    assert not list((tmp_path / "members").glob("*.invalid")) and computed == []


def test_other_settings_are_refused(tmp_path):
    _run(tmp_path)
    with pytest.raises(ValueError, match="computed with compute .*quick_member.*not .*other_member"):
        _run(tmp_path, compute=other_member)
    assert computed == []


def test_the_commands_messages_for_invalid_members(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(E, "compute_member", quick_member)
    monkeypatch.setattr(E, "member_entries", lambda study: __import__("pandas").DataFrame(
        columns=["entry", "paper", "model", "paper ±"]))
    assert main(["ensemble", "--out", str(tmp_path), "--n", "3", "--n-jobs", "1"]) == 0
    capsys.readouterr()
    _damage(tmp_path / "members" / "member-0000.csv", "set status=maybe")
    assert main(["ensemble", "--out", str(tmp_path), "--n", "3", "--n-jobs", "1"]) == 0
    err = capsys.readouterr().err
    assert "warning: member file" in err and "member-0000.csv is invalid" in err
    assert "1 computed now" in err


@pytest.mark.parametrize("where, match", [
    ("members", "members is a file, not the folder of the member files"),
    ("ensemble.csv", "ensemble.csv is a folder"),
    ("ensemble.json", "ensemble.json is a folder"),
])
def test_a_folder_that_cannot_take_the_results_is_refused_before_computing(tmp_path, capsys, where, match):
    if where == "members":
        (tmp_path / where).write_text("x")
    else:
        (tmp_path / where).mkdir()
    with pytest.raises(ValueError, match=match):
        _run(tmp_path)
    assert computed == []
    assert main(["ensemble", "--out", str(tmp_path), "--n", "2", "--n-jobs", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and match.split(" is ")[-1] in err[0]


def _dead_pid():
    import subprocess
    import sys

    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_a_second_run_into_the_same_folder_is_refused(tmp_path, capsys):
    import socket
    import subprocess
    import sys

    nested = []

    def member_that_starts_another_run(index, seed):
        if index == 0:
            try:
                _run(tmp_path, n=1)
            except ensemble_files.EnsembleLocked as exc:
                nested.append(str(exc))
        return quick_member(index, seed)

    E.run_ensemble(tmp_path, n=2, compute=member_that_starts_another_run, n_jobs=1, progress=False, reference=False)
    assert len(nested) == 1 and f"pid {os.getpid()}" in nested[0] and ".ensemble.lock" in nested[0]
    assert len(nested[0]) < 400
    assert not (tmp_path / ".ensemble.lock").exists()  # released when the run ended
    # a lock held by a live process of this machine: refused, nothing computed
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        (tmp_path / ".ensemble.lock").write_text(f"{live.pid} {socket.gethostname()}\n")
        with pytest.raises(ensemble_files.EnsembleLocked, match=f"another ensemble run \\(pid {live.pid}"):
            _run(tmp_path / "", n=3)
        assert computed == []
        assert main(["ensemble", "--out", str(tmp_path), "--n", "3", "--n-jobs", "1"]) == 2
        assert "another ensemble run" in capsys.readouterr().err
    finally:
        live.kill()
        live.wait()
    # a lock of another machine cannot be checked: refused
    (tmp_path / ".ensemble.lock").write_text("1 some-other-host\n")
    with pytest.raises(ensemble_files.EnsembleLocked, match="some-other-host"):
        _run(tmp_path, n=3)


def test_a_stale_lock_is_taken_over(tmp_path):
    lock = tmp_path / ".ensemble.lock"
    import socket

    lock.write_text(f"{_dead_pid()} {socket.gethostname()}\n")
    (tmp_path / "members").mkdir()
    (tmp_path / "members" / ".member-0000.csv.dead.tmp").write_text("half")  # left by a killed run
    with pytest.warns(ensemble_files.MemberFileWarning, match="took over the lock"):
        ens = _run(tmp_path)
    assert ens.size == 3 and not lock.exists()
    assert not list(tmp_path.rglob("*.tmp"))
    lock.write_text("")  # garbled by a crash, long ago
    os.utime(lock, (1e9, 1e9))
    with pytest.warns(ensemble_files.MemberFileWarning, match="took over the lock"):
        _run(tmp_path)
    lock.write_text("")  # being written right now: refused
    with pytest.raises(ensemble_files.EnsembleLocked, match="just starting"):
        _run(tmp_path)


# ------------------------------------------------------------------ SIGTERM, like Ctrl-C

import signal  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import textwrap  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _child(tmp_path, script, *args, marker="none"):
    (tmp_path / "child.py").write_text(textwrap.dedent(script))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(tmp_path)]), "SSCLIB_TEST_MARK": marker}
    return subprocess.Popen([sys.executable, str(tmp_path / "child.py"), *map(str, args)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for(path, proc, seconds=60.0):
    end = time.monotonic() + seconds
    while not path.exists():
        if proc.poll() is not None:
            raise AssertionError(f"child ended early: {proc.communicate()}")
        if time.monotonic() > end:
            proc.kill()
            raise AssertionError("child did not get there in time")
        time.sleep(0.02)


REPRODUCE_CHILD = """
    import os, sys, time
    from pathlib import Path
    import pandas as pd
    from ssclib import fileio
    from ssclib.cli import reproduce
    from ssclib.cli.main import main

    out, ready, phase = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3]
    reproduce.REGISTERING_MODULES[:] = []
    for name in ("a.csv", "b.csv"):
        reproduce.register(name)(lambda name=name: pd.DataFrame({"table": [name], "model": ["new"]}))
    real_write, real_replace = fileio.write_temporary, os.replace
    if phase == "write":  # SIGTERM after the first temporary file is written
        def slow_write(path, result):
            if Path(path).name == "b.csv":  # a.csv's temporary file is written
                ready.write_text("x")
                time.sleep(30)
            return real_write(path, result)
        reproduce.write_temporary = slow_write
    elif phase == "switch":  # SIGTERM between the renames of the switch
        def slow_replace(src, dst):
            real_replace(src, dst)
            if Path(dst).name == "a.csv":
                ready.write_text("x")
                time.sleep(1.0)
        os.replace = slow_replace
    elif phase == "kill":  # killed outright between the renames
        def killing_replace(src, dst):
            real_replace(src, dst)
            if Path(dst).name == "a.csv":
                os.kill(os.getpid(), 9)
        os.replace = killing_replace
    sys.exit(main(["reproduce", "--out", str(out)]))
"""


def _old_tables(out):
    out.mkdir()
    for name in ("a.csv", "b.csv", "other.txt"):
        (out / name).write_text("old\n")


@pytest.mark.parametrize("phase", ["write", "switch"])
def test_sigterm_mid_reproduce_is_clean(tmp_path, phase):
    out = tmp_path / "out"
    _old_tables(out)
    proc = _child(tmp_path, REPRODUCE_CHILD, out, tmp_path / "ready", phase)
    _wait_for(tmp_path / "ready", proc)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 143, err
    line = err.strip().splitlines()[-1]
    assert line.startswith("error: stopped by SIGTERM") and "Traceback" not in err
    assert sorted(p.name for p in out.iterdir()) == ["a.csv", "b.csv", "other.txt"]  # no temporary file
    contents = {(out / n).read_text() for n in ("a.csv", "b.csv")}
    if phase == "write":
        assert contents == {"old\n"} and "no table was written" in line
    else:  # the switch is finished before the command ends: all new, no mix
        assert all("new" in c for c in contents) and "all 2 table(s) had been written" in line


def test_a_switch_cut_short_by_a_kill_is_finished_by_the_next_run(tmp_path):
    from ssclib.cli import reproduce

    out = tmp_path / "out"
    _old_tables(out)
    proc = _child(tmp_path, REPRODUCE_CHILD, out, tmp_path / "ready", "kill")
    proc.communicate(timeout=30)
    assert proc.returncode == -9
    assert (out / reproduce.SWITCH_JOURNAL).exists()  # mid-switch: a.csv new, b.csv old
    assert "new" in (out / "a.csv").read_text() and (out / "b.csv").read_text() == "old\n"
    assert reproduce.complete_switch(out) == ["b.csv"]
    assert "new" in (out / "b.csv").read_text()
    assert sorted(p.name for p in out.iterdir()) == ["a.csv", "b.csv", "other.txt"]
    assert reproduce.complete_switch(out) == []
    (out / reproduce.SWITCH_JOURNAL).write_text("{not json")
    with pytest.raises(ValueError, match="not a journal"):
        reproduce.complete_switch(out)


def test_sigterm_is_held_back_while_files_are_switched():
    from ssclib import fileio

    done = []
    with pytest.raises(fileio.Terminated), fileio.sigterm_as_interrupt():
        with fileio.sigint_held_back():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            done.append("renamed")
    assert done == ["renamed"]
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    assert fileio.interrupt_exit_code(fileio.Terminated()) == 143
    assert fileio.interrupt_exit_code(KeyboardInterrupt()) == 130


ENSEMBLE_CHILD = """
    import sys
    from ssclib.cli.main import main
    import ssclib.study.ensemble as E
    import slow_member
    E.compute_member = slow_member.slow_member
    sys.exit(main(["ensemble", "--out", sys.argv[1], "--n", "6", "--n-jobs", "2"]))
"""

SLOW_MEMBER = """
import os, sys, time
from pathlib import Path

def slow_member(index, seed):
    pids = Path(os.environ["SLOW_MEMBER_PIDS"])
    (pids / str(os.getpid())).write_text(str(index))
    if index >= 1:
        time.sleep(60)
    return {"member": index, "seed": seed, "status": "ok", "reason": "", "seconds": 0.01, "fit cost": 0.01}
"""


def test_sigterm_mid_ensemble_leaves_no_worker(tmp_path, processes_with):
    (tmp_path / "slow_member.py").write_text(SLOW_MEMBER)
    pids = tmp_path / "pids"
    pids.mkdir()
    os.environ["SLOW_MEMBER_PIDS"] = str(pids)
    marker = f"ensemble-{os.getpid()}-{time.monotonic_ns()}"
    try:
        proc = _child(tmp_path, ENSEMBLE_CHILD, tmp_path / "out", marker=marker)
    finally:
        del os.environ["SLOW_MEMBER_PIDS"]
    try:
        end = time.monotonic() + 120
        while len(list(pids.iterdir())) < 2 or not (tmp_path / "out" / "members" / "member-0000.csv").exists():
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < end, "the workers did not start"
            time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == 143, err
        assert err.strip().splitlines()[-1].startswith("error: stopped by SIGTERM; 1 member(s) are in")
        end = time.monotonic() + 10
        while processes_with(marker) and time.monotonic() < end:
            time.sleep(0.1)
        assert processes_with(marker) == []  # no loky worker, no resource tracker
    finally:  # whatever happened, leave no process of this test behind
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for pid in processes_with(marker):
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
    assert not (tmp_path / "out" / ".ensemble.lock").exists()
    assert not list((tmp_path / "out").rglob("*.tmp"))


# ------------------------------------------------------------------ property tests of the checks

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from ssclib.model import grid  # noqa: E402

_FAST = settings(max_examples=60, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

_anything = st.one_of(st.none(), st.booleans(), st.text(max_size=4), st.lists(st.integers(), max_size=2),
                      st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12))
_lengths = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([1e-300, 1e300, 0.0, -0.0]),
                     st.floats(1.0, 1e5), st.none(), st.text(max_size=3))


def _refused_well(exc, *names):
    msg = str(exc)
    assert isinstance(exc, (TypeError, ValueError, KeyError)), repr(exc)
    assert any(n in msg for n in names), msg
    assert len(msg) < 400, msg


@_FAST
@given(nx=st.one_of(_anything, st.integers(1, 8)), ny=st.one_of(st.none(), _anything, st.integers(1, 8)),
       lx=st.one_of(st.just(1200.0), _lengths), ly=st.one_of(st.just(1140.0), _lengths),
       hz=st.one_of(st.just(0.05), _lengths))
def test_space_grid_refuses_or_builds_a_small_platform_fast(nx, ny, lx, ly, hz):
    t = time.perf_counter()
    ok_int = lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 1  # noqa: E731
    ok_len = lambda v: isinstance(v, float) and 1.0 <= v <= 1e5  # noqa: E731
    valid = (ok_int(nx) and (ny is None or ok_int(ny)) and ok_len(lx) and ok_len(ly)
             and isinstance(hz, float) and 1e-4 <= hz <= 10.0)
    if valid:
        n_y = max(1, round(nx * ly / lx)) if ny is None else ny
        if 3 * (nx + 1) * (n_y + 1) > 3000:  # valid but large: the check of the size alone
            if 3 * (nx + 1) * (n_y + 1) > grid.MAX_GRID_DOF:
                with pytest.raises(ValueError, match="MAX_GRID_DOF"):
                    grid.space_grid(nx, ny, length_x=lx, length_y=ly, suspension_hz=hz)
            return
    try:
        s = grid.space_grid(nx, ny, length_x=lx, length_y=ly, suspension_hz=hz)
    except (TypeError, ValueError) as exc:
        assert not valid or "MAX_GRID_DOF" in str(exc), exc
        _refused_well(exc, "nx", "ny", "length_x", "length_y", "suspension_hz")
    else:
        assert valid and s.n == 3 * (nx + 1) * (s.info["bays"][1] + 1)
        assert np.all(np.isfinite(s.K.data)) and np.all(np.isfinite(s.M.data))
    assert time.perf_counter() - t < 2.0


@_FAST
@given(n=st.one_of(_anything, st.integers(12, 10**6)), lx=st.one_of(st.just(1200.0), _lengths),
       ly=st.one_of(st.just(1140.0), _lengths))
def test_bays_for_dof_refuses_or_answers(n, lx, ly):
    try:
        nx, ny = grid.bays_for_dof(n, lx, ly)
    except (TypeError, ValueError) as exc:
        _refused_well(exc, "n_dof", "length_x", "length_y")
    else:
        assert nx >= 1 and ny >= 1 and 3 * (nx + 1) * (ny + 1) <= 2 * grid.MAX_GRID_DOF


def test_space_grid_limits_stated():
    for call, match in ((lambda: grid.space_grid(100000), "more than MAX_GRID_DOF = 1,000,000"),
                        (lambda: grid.space_grid(2, length_x=0.01), r"length_x \(in.\) must lie in \[1, 100000\]"),
                        (lambda: grid.space_grid(1, length_x=1e300), "length_x"),
                        (lambda: grid.space_grid(2, suspension_hz=1e-300), "suspension_hz"),
                        (lambda: grid.space_grid(2, suspension_hz=1e300), "suspension_hz"),
                        (lambda: grid.space_grid(600, 600), "MAX_GRID_DOF"),
                        (lambda: grid.bays_for_dof(10**12), "n_dof"),
                        (lambda: grid.bays_for_dof(100, 1e-300, 1e300), "length_y")):
        t = time.perf_counter()
        with pytest.raises(ValueError, match=match):
            call()
        assert time.perf_counter() - t < 0.5


_mm_words = st.sampled_from(["%%MatrixMarket", "matrix", "coordinate", "array", "real", "integer", "complex",
                             "pattern", "general", "symmetric", "hermitian", "1", "2", "3", "0", "-1", "1.5",
                             "nan", "inf", "abc", "%", "\n", "\n", "\n", " ", "2000000000", "1e3", "\x00"])


@_FAST
@given(words=st.lists(_mm_words, max_size=40), banner=st.booleans(), gz=st.booleans())
def test_any_matrix_market_text_is_read_or_refused_naming_the_file(tmp_path, words, banner, gz):
    text = ("%%MatrixMarket matrix coordinate real symmetric\n" if banner else "") + " ".join(words)
    k = _mm(tmp_path, text, "K.mtx", gz)
    m = _mm(tmp_path, GOOD_M, "M.mtx")
    t = time.perf_counter()
    try:
        s = SparseStructure.from_matrix_market(m, k)
    except (ValueError, OSError) as exc:
        msg = str(exc)
        assert ("K_file" in msg and "K.mtx" in msg) or "stiffness" in msg, msg
        assert len(msg) < 400, msg
    else:
        assert s.n == 2 and np.all(np.isfinite(s.K.toarray()))
    assert time.perf_counter() - t < 2.0


@_FAST
@given(st.lists(st.floats(-10, 10, allow_nan=False), min_size=3, max_size=3), st.sampled_from([".mtx", ".mtx.gz"]))
def test_matrix_market_round_trip_of_any_symmetric_pair(tmp_path, offdiag, suffix):
    K = np.diag([30.0, 30.0, 30.0]) + np.array([[0, offdiag[0], offdiag[1]], [0, 0, offdiag[2]], [0, 0, 0]])
    K = K + np.triu(K, 1).T
    s = SparseStructure(sp.identity(3), K, ("a", "b", "c"))
    s.to_matrix_market(tmp_path / f"M{suffix}", tmp_path / f"K{suffix}")
    back = SparseStructure.from_matrix_market(tmp_path / f"M{suffix}", tmp_path / f"K{suffix}", s.dof_labels)
    assert np.array_equal(back.K.toarray(), s.K.toarray()) and np.array_equal(back.M.toarray(), s.M.toarray())


_not_paths = st.one_of(st.none(), st.booleans(), st.lists(st.integers(), max_size=2), st.floats(), st.integers())


@_FAST
@given(m=_not_paths, k=st.one_of(_not_paths, st.just("")))
def test_matrix_market_paths_must_be_paths(m, k):
    s = SparseStructure(sp.identity(2), sp.identity(2), ("a", "b"))
    for call in (lambda: s.to_matrix_market(m, k), lambda: SparseStructure.from_matrix_market(m, k)):
        with pytest.raises((TypeError, ValueError, FileNotFoundError)) as info:
            call()
        assert "M_file" in str(info.value) or "K_file" in str(info.value)


@_FAST
@given(n=st.one_of(_anything, st.integers(-3, 3)), seed=st.one_of(_anything, st.integers(-3, 3)),
       n_jobs=st.one_of(_anything, st.integers(-2, 2)))
def test_run_ensemble_arguments_refused_before_computing(tmp_path, n, seed, n_jobs):
    computed.clear()
    good = (isinstance(n, int) and not isinstance(n, bool) and n >= 1 and isinstance(seed, int)
            and not isinstance(seed, bool) and seed >= 0
            and (n_jobs is None or (isinstance(n_jobs, int) and not isinstance(n_jobs, bool) and n_jobs != 0)))
    if good:
        return  # computing is not what this test is for
    with pytest.raises((TypeError, ValueError)) as info:
        E.run_ensemble(tmp_path / "o", n=n, seed=seed, n_jobs=n_jobs, compute=quick_member, progress=False)
    _refused_well(info.value, "n ", "n (", "seed", "n_jobs")
    assert computed == [] and not (tmp_path / "o").exists()


_member_text = ("member,seed,status,reason,seconds,fit cost,lab E_steel,table2 LQR mode 1\n"
                "2,1990,ok,,0.01,0.01,30000002.0,0.62\n")


@_FAST
@given(cuts=st.lists(st.tuples(st.integers(0, len(_member_text)), st.sampled_from(["", ",", "x", "\n", '"', "\x00",
                                                                                     "nan", "maybe", "-"])),
                     min_size=1, max_size=4))
def test_a_mangled_member_file_is_refused_or_read_as_a_valid_row(tmp_path, cuts):
    from ssclib.study import ensemble_files as F

    text = _member_text
    for pos, piece in cuts:
        text = text[:pos] + piece + text[pos + 1:]
    p = tmp_path / "member-0002.csv"
    p.write_text(text)
    try:
        row = F._parse_member(p, 2, tuple(_member_text.split("\n")[0].split(",")))
    except F._Invalid as exc:
        assert 0 < len(str(exc)) < 300
    else:
        assert row["member"] == 2 and row["status"] in F.STATUSES
        numbers = [v for c, v in row.items() if c not in ("status", "reason")]
        assert all(isinstance(v, (int, float)) for v in numbers)
        if row["status"] == "ok":
            assert np.isfinite(row["fit cost"]) and np.isfinite(row["lab E_steel"])
        else:
            assert row["reason"].strip()


# ------------------------------------------------------------------ the commands, probed


@pytest.mark.parametrize("args, match", [
    (["--n", "99999999999999999999999"], "--n: must be at most 100,000"),
    (["--seed", str(2**63)], "--seed: must be below 2\\*\\*63"),
    (["--n-jobs", "100000"], "--n-jobs: must be between -1024 and 1024"),
    (["--n", "1", "--out", "/proc/no-such-folder"], "cannot write to the folder /proc/no-such-folder"),
])
def test_ensemble_command_bounds(tmp_path, capsys, args, match):
    import re

    argv = ["ensemble", "--out", str(tmp_path / "e"), *args]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert re.search(match, err) and len(err) < 300, err
    assert not (tmp_path / "e").exists()


def test_run_ensemble_bounds():
    with pytest.raises(ValueError, match="n .*<= 100,000"):
        E.run_ensemble("unused", n=10**23, compute=quick_member)
    with pytest.raises(ValueError, match="seed must be an integer >= 0 and < 2\\*\\*63"):
        E.run_ensemble("unused", n=1, seed=2**63, compute=quick_member)
    with pytest.raises(ValueError, match="n_jobs"):
        E.run_ensemble("unused", n=1, n_jobs=10**6, compute=quick_member)
    assert not os.path.exists("unused")


def test_members_a_broken_link_and_member_files_that_are_devices_or_huge(tmp_path, capsys):
    from ssclib.study import ensemble_files as F

    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "members").symlink_to(tmp_path / "nowhere")
    assert main(["ensemble", "--out", str(tmp_path / "a"), "--n", "1"]) == 2
    assert "members is a broken symbolic link" in capsys.readouterr().err
    folder = tmp_path / "b" / "members"
    folder.mkdir(parents=True)
    (folder / "member-0000.csv").symlink_to("/dev/zero")
    (folder / "member-0001.csv").write_text("member,seed,status,reason\n" + "1,1990,ok," + "x" * (2 << 20) + "\n")
    valid, invalid = F.scan_members(folder, 1990)
    assert valid == {}
    assert [(p.name, why) for p, why in invalid] == [
        ("member-0000.csv", "it is not a regular file"),
        ("member-0001.csv", "it is 2,097,189 bytes, far more than a member's row")]


def test_written_gzip_files_are_the_shipped_bytes(tmp_path):
    s = grid.space_grid(*grid.EXAMPLE_BAYS)
    s.to_matrix_market(tmp_path / "M.mtx.gz", tmp_path / "K.mtx.gz")
    for n in "MK":
        assert (tmp_path / f"{n}.mtx.gz").read_bytes() == (ROOT / "ssclib" / "data" / f"grid_example_{n}.mtx.gz").read_bytes()


def test_reproduce_with_a_folder_in_place_of_the_journal(tmp_path, capsys, monkeypatch):
    import pandas as pd

    from ssclib.cli import reproduce

    monkeypatch.setattr(reproduce, "REGISTERING_MODULES", [])
    monkeypatch.setattr(reproduce, "TABLES", type(reproduce.TABLES)())
    reproduce.register("a.csv")(lambda: pd.DataFrame({"model": [1]}))
    (tmp_path / reproduce.SWITCH_JOURNAL).mkdir()
    assert main(["reproduce", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "is not a file" in err and "Traceback" not in err and not (tmp_path / "a.csv").exists()
    (tmp_path / reproduce.SWITCH_JOURNAL).rmdir()
    monkeypatch.setattr(reproduce, "write_switch_journal", lambda *a: (_ for _ in ()).throw(OSError(28, "full")))
    assert main(["reproduce", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "could not write the journal" in err and sorted(p.name for p in tmp_path.iterdir()) == []


# ------------------------------------------------------------------ the ensemble's results, probed


@pytest.fixture(scope="module")
def shipped():
    return ensemble_results.load_ensemble()


def test_ensemble_results_refuse_bad_arguments(shipped, tmp_path):
    import pandas as pd

    entry = shipped.entries[0]
    (tmp_path / "empty.csv").write_text("")
    (tmp_path / "other.csv").write_text("a,b\n1,2\n")
    (tmp_path / "m.csv").write_text("member,seed,status,reason\n0,1,ok,\n")
    (tmp_path / "m.json").write_text("{garbled")
    cases = [
        (lambda: ensemble_results.load_ensemble(tmp_path / "empty.csv"), ValueError, "empty.csv is not an ensemble table"),
        (lambda: ensemble_results.load_ensemble(tmp_path / "other.csv"), ValueError, "lacks the columns"),
        (lambda: ensemble_results.load_ensemble(tmp_path / "m.csv"), ValueError, "m.json is not the JSON provenance"),
        (lambda: ensemble_results.load_ensemble(3), TypeError, "path must be"),
        (lambda: shipped.values(3), TypeError, "entry must be"),
        (lambda: shipped.band(entry, "0.9"), TypeError, "level"),
        (lambda: shipped.band(entry, 1.0), ValueError, "level"),
        (lambda: shipped.summary(level=True), TypeError, "level"),
        (lambda: shipped.summary(reference=3), TypeError, "reference"),
        (lambda: shipped.summary(reference=pd.DataFrame({"x": [1]})), ValueError, "reference lacks"),
        (lambda: shipped.fraction(lambda r: 1 / 0), ValueError, "condition raised ZeroDivisionError.*member 0"),
        (lambda: shipped.fraction(lambda r: "yes"), TypeError, "must return True or False"),
        (lambda: ensemble_results.entry_rows(3, "x"), TypeError, "summary must be"),
        (lambda: ensemble_results.entry_rows(shipped.summary(), 3), TypeError, "prefix"),
        (lambda: ensemble_results.inside_counts(pd.DataFrame()), ValueError, "summary lacks the columns"),
        (lambda: ensemble_targets.member_targets(1, perturbation=3), TypeError, "perturbation"),
        (lambda: E.compute_member(-1), ValueError, "index must be an integer >= 0"),
        (lambda: E.compute_member(0, seed=1.5), ValueError, "seed"),
        (lambda: E.compute_member(0, max_cost_ratio=-1), ValueError, "max_cost_ratio"),
        (lambda: E.compute_member(0, perturbation="x"), TypeError, "perturbation"),
        (lambda: ensemble_results.Ensemble(shipped.members, provenance=3), TypeError, "provenance"),
        (lambda: E.ensemble_summary(scenario=3), TypeError, "scenario must be"),
        (lambda: E.ensemble_summary(ensemble=3), TypeError, "ensemble must be"),
    ]
    for call, error, match in cases:
        with pytest.raises(error, match=match) as info:
            call()
        assert len(str(info.value)) < 400


@_FAST
@given(level=st.one_of(_anything, st.floats(-1, 2)), entry=st.one_of(_anything, st.sampled_from(["x", "lab E_steel"])))
def test_ensemble_band_arguments(shipped, level, entry):
    try:
        med, lo, hi, n = shipped.band(entry, level)
    except (TypeError, ValueError, KeyError) as exc:
        _refused_well(exc, "level", "entry")
    else:
        assert 0 < level < 1 and isinstance(entry, str) and (n == 0 or lo <= med <= hi)

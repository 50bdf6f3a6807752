"""The command line ``python -m ssclib reproduce`` and the table registry behind it."""

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ssclib import study
from ssclib import fileio
from ssclib.cli import reproduce
from ssclib.cli.main import main


@pytest.fixture
def empty_registry(monkeypatch):
    """An empty table registry (and no registering modules) for the duration of one test."""
    monkeypatch.setattr(reproduce, "TABLES", reproduce.TABLES.__class__())
    monkeypatch.setattr(reproduce, "REGISTERING_MODULES", [])
    return reproduce.TABLES


def _tiny_table():
    return pd.DataFrame({"mode": [1, 2], "paper": [12.0, None], "model": [11.9, 30.1]})


def test_help_runs_as_a_module():
    result = subprocess.run(
        [sys.executable, "-m", "ssclib", "--help"], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0
    assert "reproduce" in result.stdout


def test_reproduce_help_lists_the_contract_tables(capsys):
    assert main(["reproduce", "--help"]) == 0
    out = capsys.readouterr().out
    for name in ("frequencies.csv", "table1.csv", "table5.csv", "parameters.csv", "fig5.csv"):
        assert name in out


def test_reproduce_writes_registered_tables_into_a_new_folder(empty_registry, tmp_path, capsys):
    reproduce.register("tiny.csv")(_tiny_table)
    reproduce.register("matrix.csv")(lambda: np.arange(6.0).reshape(2, 3))
    out = tmp_path / "new" / "results"

    assert main(["reproduce", "--out", str(out)]) == 0

    table = pd.read_csv(out / "tiny.csv")
    assert list(table.columns) == ["mode", "paper", "model"]
    assert table["model"].tolist() == [11.9, 30.1]
    assert np.isnan(table["paper"][1])
    matrix = np.loadtxt(out / "matrix.csv", delimiter=",")
    np.testing.assert_array_equal(matrix, np.arange(6.0).reshape(2, 3))
    with open(out / "matrix.csv") as f:
        assert f.readline().count(",") == 2  # no header line
    printed = capsys.readouterr().out
    assert "computed tiny.csv (2 rows)" in printed
    assert "computed matrix.csv (2 rows)" in printed
    assert f"wrote 2 table(s) to {out}" in printed
    assert "overwrit" not in printed
    assert sorted(p.name for p in out.iterdir()) == ["matrix.csv", "tiny.csv"]  # no temporaries


def test_only_writes_the_named_tables(empty_registry, tmp_path):
    reproduce.register("a.csv")(_tiny_table)
    reproduce.register("b.csv")(_tiny_table)
    assert main(["reproduce", "--out", str(tmp_path), "--only", "b.csv"]) == 0
    assert not (tmp_path / "a.csv").exists()
    assert (tmp_path / "b.csv").exists()


def test_unknown_only_name_is_a_usage_error(empty_registry, tmp_path, capsys):
    reproduce.register("a.csv")(_tiny_table)
    assert main(["reproduce", "--out", str(tmp_path), "--only", "nope.csv"]) == 2
    err = capsys.readouterr().err
    assert "nope.csv" in err and "a.csv" in err
    assert len(err.strip().splitlines()) == 1


def test_only_name_without_csv_suggests_the_file_name(empty_registry, tmp_path, capsys):
    reproduce.register("table2.csv")(_tiny_table)
    reproduce.register("table4.csv")(_tiny_table)
    assert main(["reproduce", "--out", str(tmp_path), "--only", "table2"]) == 2
    assert "did you mean table2.csv?" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_only_name_given_twice_is_a_usage_error(empty_registry, tmp_path, capsys):
    calls = []
    reproduce.register("a.csv")(lambda: calls.append("a") or _tiny_table())
    argv = ["reproduce", "--out", str(tmp_path), "--only", "a.csv", "a.csv"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "a.csv given more than once in --only" in err[0]
    assert calls == []


def test_only_given_twice_takes_both_lists(empty_registry, tmp_path):
    for name in ("a.csv", "b.csv", "c.csv"):
        reproduce.register(name)(_tiny_table)
    argv = ["reproduce", "--out", str(tmp_path), "--only", "c.csv", "--only", "a.csv"]
    assert main(argv) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "c.csv"]


def test_failing_table_gives_exit_code_1_names_the_table_and_writes_nothing(
    empty_registry, tmp_path, capsys
):
    def broken():
        raise ValueError("closed loop is unstable")

    reproduce.register("good.csv")(_tiny_table)
    reproduce.register("broken.csv")(broken)
    (tmp_path / "good.csv").write_text("previous\n")

    assert main(["reproduce", "--out", str(tmp_path)]) == 1

    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("error: ")
    assert "broken.csv" in lines[0] and "closed loop is unstable" in lines[0]
    assert "--traceback" in lines[0]
    assert "Traceback" not in captured.err
    # good.csv was computed, but nothing is written unless every table is: the old file stays
    assert (tmp_path / "good.csv").read_text() == "previous\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["good.csv"]


def test_traceback_flag_shows_the_traceback(empty_registry, tmp_path, capsys):
    reproduce.register("broken.csv")(lambda: 1 / 0)
    assert main(["reproduce", "--out", str(tmp_path), "--traceback"]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_write_tables_chains_the_original_exception(empty_registry, tmp_path):
    def broken():
        raise KeyError("w5")

    reproduce.register("broken.csv")(broken)
    with pytest.raises(reproduce.TableError, match="broken.csv") as info:
        reproduce.write_tables(tmp_path, progress=None)
    assert isinstance(info.value.__cause__, KeyError)
    assert info.value.name == "broken.csv"


def test_a_table_of_the_wrong_type_fails_clearly(empty_registry, tmp_path):
    reproduce.register("wrong.csv")(lambda: [1, 2, 3])
    with pytest.raises(reproduce.TableError, match="DataFrame or a 2-D numpy array"):
        reproduce.write_tables(tmp_path, progress=None)


def test_no_tables_registered_prints_a_note(empty_registry, tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path / "out")]) == 0
    assert "no tables are registered" in capsys.readouterr().out


def test_usage_errors_exit_with_2(capsys):
    assert main([]) == 2
    assert main(["reproduce"]) == 2  # --out is required
    assert main(["frobnicate"]) == 2


def test_register_rejects_bad_and_duplicate_names(empty_registry):
    with pytest.raises(ValueError, match="ending in '.csv'"):
        reproduce.register("table1")
    with pytest.raises(ValueError, match="plain file name"):
        reproduce.register("sub/table1.csv")
    reproduce.register("t.csv")(_tiny_table)
    with pytest.raises(ValueError, match="already registered"):
        reproduce.register("t.csv")(_tiny_table)


def test_write_matrix_csv_round_trips_and_rejects_bad_input(tmp_path):
    rng = np.random.default_rng(0)
    a = rng.standard_normal((48, 48))
    path = fileio.write_matrix_csv(tmp_path / "m.csv", a)
    np.testing.assert_array_equal(np.loadtxt(path, delimiter=","), a)
    with pytest.raises(ValueError, match="2-D"):
        fileio.write_matrix_csv(tmp_path / "v.csv", np.ones(3))
    with pytest.raises(ValueError, match="NaN"):
        fileio.write_matrix_csv(tmp_path / "n.csv", np.array([[1.0, np.nan]]))
    with pytest.raises(ValueError, match="real"):
        fileio.write_matrix_csv(tmp_path / "c.csv", np.array([[1j]]))


def test_load_all_imports_the_registering_modules(empty_registry, monkeypatch):
    monkeypatch.setattr(reproduce, "REGISTERING_MODULES", ["ssclib.core.elements"])
    assert reproduce.load_all() == []
    assert "ssclib.core.elements" in sys.modules


def test_reproduce_module_imports_only_numpy_pandas_and_the_standard_library():
    # The registry must stay light: the modules that compute tables are imported by load_all().
    import ast
    import inspect

    tree = ast.parse(inspect.getsource(reproduce))
    imported = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            imported.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            imported.add(node.module.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            imported.add("." + (node.module or ""))
    third_party = imported - set(sys.stdlib_module_names)
    assert third_party <= {"numpy", "pandas", ".fileio"}, third_party
    # and ssclib.fileio itself imports nothing of the package
    tree = ast.parse(inspect.getsource(fileio))
    assert not [n for n in tree.body if isinstance(n, ast.ImportFrom) and n.level > 0]


def test_a_missing_design_section_is_an_error_not_half_a_table(monkeypatch, scenario):
    import ssclib.study.drf

    monkeypatch.delattr(ssclib.study.drf, "table2")
    with pytest.raises(AttributeError, match="table2"):
        study.tables.table2(scenario)


# --- Safety of the output folder ---------------------------------------------------------------
# Every refusal is one line on stderr starting with "error: ", and comes before any table is
# computed; a failure or an interruption leaves the folder exactly as it was.


def _error_line(capsys) -> str:
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("error: ")
    assert "Traceback" not in captured.err
    return lines[0]


def _snapshot(folder):
    """Every entry of ``folder`` (hidden ones included) with its bytes."""
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@pytest.fixture
def counted_table(empty_registry):
    """A registered table ``t.csv`` that records each time it is computed."""
    calls = []

    def table():
        calls.append(1)
        return _tiny_table()

    reproduce.register("t.csv")(table)
    return calls


@pytest.fixture
def previous_set(empty_registry, tmp_path):
    """Tables a.csv, b.csv (DataFrames) and m.csv (matrix), with a previous run's files in out/."""
    reproduce.register("a.csv")(_tiny_table)
    reproduce.register("b.csv")(_tiny_table)
    reproduce.register("m.csv")(lambda: np.eye(3))
    out = tmp_path / "out"
    out.mkdir()
    for name in ("a.csv", "b.csv", "m.csv"):
        (out / name).write_text(f"previous {name}\n")
    (out / "notes.txt").write_text("mine\n")
    return out


@pytest.mark.parametrize("relative", ["file.csv", "file.csv/sub", "file.csv/sub/deeper"])
def test_out_that_is_or_passes_through_a_file_is_refused_before_computing(
    counted_table, tmp_path, capsys, relative
):
    (tmp_path / "file.csv").write_text("keep\n")
    assert main(["reproduce", "--out", str(tmp_path / relative)]) == 2
    line = _error_line(capsys)
    assert "--out" in line and "file.csv" in line and "not a folder" in line
    assert counted_table == []
    assert _snapshot(tmp_path) == {"file.csv": b"keep\n"}


def test_out_that_is_a_broken_link_is_refused(counted_table, tmp_path, capsys):
    (tmp_path / "link").symlink_to(tmp_path / "missing")
    assert main(["reproduce", "--out", str(tmp_path / "link")]) == 2
    assert "broken symbolic link" in _error_line(capsys)
    assert counted_table == []


@pytest.mark.parametrize("value", ["", "  "])
def test_empty_out_is_refused_and_nothing_lands_in_the_current_folder(
    counted_table, tmp_path, monkeypatch, capsys, value
):
    monkeypatch.chdir(tmp_path)
    assert main(["reproduce", "--out", value]) == 2
    line = _error_line(capsys)
    assert "--out is" in line and "for example --out results" in line
    assert counted_table == []
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("relative", [".", "new/sub"])
def test_out_without_write_permission_is_refused(
    counted_table, tmp_path, monkeypatch, capsys, relative
):
    # Root may write anywhere, so the permission check itself is what is replaced here.
    real_access = os.access
    locked = tmp_path.resolve()
    monkeypatch.setattr(
        reproduce.os,
        "access",
        lambda path, mode, **kw: False if Path(path).resolve() == locked else real_access(
            path, mode, **kw
        ),
    )
    assert main(["reproduce", "--out", str(tmp_path / relative)]) == 2
    line = _error_line(capsys)
    assert "no permission to write in" in line and str(tmp_path) in line
    assert counted_table == []
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() == 0, reason="permissions do not bind root"
)
def test_read_only_folder_is_refused(counted_table, tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o555)
    try:
        assert main(["reproduce", "--out", str(locked / "results")]) == 2
        assert "no permission to write" in _error_line(capsys)
    finally:
        locked.chmod(0o755)
    assert counted_table == []


def test_a_folder_the_system_will_not_create_is_refused_before_computing(
    counted_table, tmp_path, monkeypatch, capsys
):
    # as /sys or /proc do for root, whom the permission check lets through
    def mkdir(self, *args, **kwargs):
        raise PermissionError(1, "Operation not permitted", str(self))

    monkeypatch.setattr(Path, "mkdir", mkdir)
    assert main(["reproduce", "--out", str(tmp_path / "new")]) == 2
    line = _error_line(capsys)
    assert f"cannot write to the folder {tmp_path / 'new'}: Operation not permitted" in line
    assert counted_table == []


def test_a_folder_without_room_for_a_file_is_refused_and_removed_again(
    counted_table, tmp_path, monkeypatch, capsys
):
    real_open = os.open

    def open_(path, flags, *args, **kwargs):
        if ".write-test." in str(path):
            raise OSError(30, "Read-only file system")
        return real_open(path, flags, *args, **kwargs)

    monkeypatch.setattr(reproduce.os, "open", open_)
    assert main(["reproduce", "--out", str(tmp_path / "new" / "sub")]) == 2
    assert "Read-only file system" in _error_line(capsys)
    assert counted_table == []
    assert list(tmp_path.iterdir()) == []  # the folders it had created are gone


def test_a_failed_run_into_a_new_folder_leaves_no_folder(empty_registry, tmp_path, capsys):
    reproduce.register("broken.csv")(lambda: 1 / 0)
    assert main(["reproduce", "--out", str(tmp_path / "new" / "sub")]) == 1
    assert "ZeroDivisionError" in _error_line(capsys)
    assert list(tmp_path.iterdir()) == []


def test_a_folder_in_the_place_of_a_table_is_refused(counted_table, tmp_path, capsys):
    (tmp_path / "t.csv").mkdir()
    assert main(["reproduce", "--out", str(tmp_path)]) == 2
    line = _error_line(capsys)
    assert "t.csv is a folder" in line and "--out" in line
    assert counted_table == []


def test_progress_is_printed_as_each_table_is_computed(empty_registry, tmp_path, capsys):
    seen_before_b = []
    reproduce.register("a.csv")(_tiny_table)

    def b():
        seen_before_b.append(capsys.readouterr().out)
        return _tiny_table()

    reproduce.register("b.csv")(b)
    assert main(["reproduce", "--out", str(tmp_path)]) == 0
    assert "computed a.csv (2 rows)" in seen_before_b[0]
    assert "computed b.csv (2 rows)" in capsys.readouterr().out


def test_overwriting_is_announced_before_computing(previous_set, capsys):
    argv = ["reproduce", "--out", str(previous_set), "--only", "b.csv", "a.csv"]
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == (
        f"2 existing table(s) in {previous_set} will be overwritten once all 2 are computed: "
        "a.csv, b.csv"
    )
    assert lines[1].startswith("computed a.csv")
    assert lines[-1] == f"wrote 2 table(s) to {previous_set}, overwriting 2"
    files = _snapshot(previous_set)
    assert files["m.csv"] == b"previous m.csv\n" and files["notes.txt"] == b"mine\n"
    assert pd.read_csv(previous_set / "a.csv")["model"].tolist() == [11.9, 30.1]
    assert sorted(files) == ["a.csv", "b.csv", "m.csv", "notes.txt"]


def test_new_files_get_the_usual_permissions(empty_registry, tmp_path):
    reproduce.register("a.csv")(_tiny_table)
    reproduce.register("m.csv")(lambda: np.eye(2))
    umask = os.umask(0o022)
    try:
        assert main(["reproduce", "--out", str(tmp_path)]) == 0
    finally:
        os.umask(umask)
    for name in ("a.csv", "m.csv"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o644


def test_ctrl_c_while_computing_leaves_the_previous_tables(previous_set, capsys):
    before = _snapshot(previous_set)

    def interrupted():
        raise KeyboardInterrupt

    reproduce.TABLES["b.csv"] = interrupted
    assert main(["reproduce", "--out", str(previous_set)]) == 130
    line = _error_line(capsys)
    assert line == f"error: interrupted; no table was written, {previous_set} is as it was"
    assert _snapshot(previous_set) == before


def test_ctrl_c_while_computing_into_a_new_folder_creates_nothing(empty_registry, tmp_path, capsys):
    reproduce.register("a.csv")(_tiny_table)
    reproduce.register("b.csv")(lambda: (_ for _ in ()).throw(KeyboardInterrupt))
    assert main(["reproduce", "--out", str(tmp_path / "new")]) == 130
    _error_line(capsys)
    assert list(tmp_path.iterdir()) == []


def _failing_after_half(exc):
    """A stand-in writer that writes half a number to the open file, then raises ``exc``."""

    def write(*args, **kwargs):  # DataFrame.to_csv(self, f, ...) or np.savetxt(f, matrix, ...)
        f = next(a for a in args if hasattr(a, "write"))
        f.write("mode,paper,model\n1,12.0,11.")
        raise exc

    return write


ENOSPC = OSError(28, "No space left on device")


@pytest.mark.parametrize("failure", [ENOSPC, KeyboardInterrupt()], ids=["ENOSPC", "Ctrl-C"])
def test_failure_while_writing_a_table_leaves_the_previous_set(
    previous_set, monkeypatch, capsys, failure
):
    before = _snapshot(previous_set)
    real_to_csv = pd.DataFrame.to_csv
    count = []

    def to_csv(self, f, *args, **kwargs):  # a.csv is written, then b.csv hits the error
        count.append(1)
        if len(count) == 2:
            return _failing_after_half(failure)(self, f)
        return real_to_csv(self, f, *args, **kwargs)

    monkeypatch.setattr(pd.DataFrame, "to_csv", to_csv)
    code = main(["reproduce", "--out", str(previous_set)])
    line = _error_line(capsys)
    if isinstance(failure, OSError):
        assert code == 1
        assert "could not write b.csv" in line and "No space left on device" in line
        assert f"no table in {previous_set} was replaced" in line
    else:
        assert code == 130 and "no table was written" in line
    assert _snapshot(previous_set) == before  # a.csv not replaced either; no temporaries


def test_disk_full_while_flushing_leaves_the_previous_set(previous_set, monkeypatch, capsys):
    before = _snapshot(previous_set)

    def fsync(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(reproduce.os, "fsync", fsync)
    assert main(["reproduce", "--out", str(previous_set)]) == 1
    assert "could not write a.csv" in _error_line(capsys)
    assert _snapshot(previous_set) == before


def test_disk_full_while_writing_a_matrix_leaves_the_previous_set(
    previous_set, monkeypatch, capsys
):
    before = _snapshot(previous_set)
    monkeypatch.setattr(np, "savetxt", _failing_after_half(OSError(28, "No space left on device")))
    assert main(["reproduce", "--out", str(previous_set)]) == 1
    assert "could not write m.csv" in _error_line(capsys)
    assert _snapshot(previous_set) == before
    # the single-file writers are atomic too
    with pytest.raises(OSError, match="No space"):
        fileio.write_matrix_csv(previous_set / "m.csv", np.eye(2))
    with pytest.raises(OSError, match="No space"):
        reproduce.write_table("m.csv", np.eye(2), previous_set)
    assert _snapshot(previous_set) == before


def test_a_refused_rename_says_which_tables_were_replaced(previous_set, monkeypatch, capsys):
    real_replace = os.replace

    def replace(src, dst):
        if Path(dst).name == "b.csv":
            raise OSError(5, "Input/output error")
        return real_replace(src, dst)

    monkeypatch.setattr(reproduce.os, "replace", replace)
    assert main(["reproduce", "--out", str(previous_set)]) == 1
    line = _error_line(capsys)
    assert "could not move b.csv into place" in line
    assert "replaced: a.csv; left as they were: b.csv, m.csv" in line
    files = _snapshot(previous_set)
    assert files["b.csv"] == b"previous b.csv\n" and files["m.csv"] == b"previous m.csv\n"
    assert sorted(files) == ["a.csv", "b.csv", "m.csv", "notes.txt"]  # temporaries removed


def test_ctrl_c_while_renaming_is_held_back_until_all_are_in_place(
    previous_set, monkeypatch, capsys
):
    real_replace = os.replace

    def replace(src, dst):
        if Path(dst).name == "a.csv":
            os.kill(os.getpid(), signal.SIGINT)
        return real_replace(src, dst)

    monkeypatch.setattr(reproduce.os, "replace", replace)
    assert main(["reproduce", "--out", str(previous_set)]) == 130
    line = _error_line(capsys)
    assert line == f"error: interrupted; all 3 table(s) had been written to {previous_set}"
    files = _snapshot(previous_set)
    assert all(not files[n].startswith(b"previous") for n in ("a.csv", "b.csv", "m.csv"))
    assert sorted(files) == ["a.csv", "b.csv", "m.csv", "notes.txt"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_write_tables_reports_an_interruption_with_what_was_written(previous_set):
    reproduce.TABLES["m.csv"] = lambda: (_ for _ in ()).throw(KeyboardInterrupt)
    with pytest.raises(reproduce.Interrupted) as info:
        reproduce.write_tables(previous_set, progress=None)
    assert info.value.written == []
    assert isinstance(info.value, KeyboardInterrupt)


def test_real_ctrl_c_gives_one_line_and_exit_code_130(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "slow.csv").write_text("previous\n")
    script = textwrap.dedent(
        """
        import sys, time
        from ssclib.cli import reproduce
        from ssclib.cli.main import main
        reproduce.REGISTERING_MODULES[:] = []

        @reproduce.register("slow.csv")
        def slow():
            print("computing", flush=True)
            time.sleep(60)

        sys.exit(main(["reproduce", "--out", sys.argv[1]]))
        """
    )
    child = subprocess.Popen(
        [sys.executable, "-c", script, str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # a child started in the background may inherit an ignored SIGINT: restore the default
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        while "computing" not in child.stdout.readline():
            assert child.poll() is None, child.stderr.read()
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=30)
    finally:
        child.kill()
    assert child.returncode == 130
    assert err.strip().splitlines() == [
        f"error: interrupted; no table was written, {out} is as it was"
    ]
    assert _snapshot(out) == {"slow.csv": b"previous\n"}


def test_check_out_dir_names_the_argument(tmp_path):
    (tmp_path / "f").write_text("")
    with pytest.raises(ValueError, match=r"^out_dir .* is a file"):
        reproduce.check_out_dir(tmp_path / "f")
    with pytest.raises(TypeError, match="out_dir must be a folder path, got int"):
        reproduce.check_out_dir(3)
    assert reproduce.check_out_dir(tmp_path / "a" / "b") == tmp_path / "a" / "b"
    assert not (tmp_path / "a").exists()  # checking changes nothing


def test_select_refuses_a_single_string_and_keeps_registration_order(empty_registry):
    reproduce.register("a.csv")(_tiny_table)
    reproduce.register("b.csv")(_tiny_table)
    assert reproduce.select(["b.csv", "a.csv"]) == ["a.csv", "b.csv"]
    with pytest.raises(TypeError, match="names must be a list"):
        reproduce.select("a.csv")


def test_a_closed_pipe_on_stdout_does_not_stop_the_run(tmp_path):
    # `python -m ssclib reproduce --out results | head -1`: the reader goes away early
    script = textwrap.dedent(
        """
        import sys
        import pandas as pd
        from ssclib.cli import reproduce
        from ssclib.cli.main import main
        reproduce.REGISTERING_MODULES[:] = []
        for name in ("a.csv", "b.csv"):
            reproduce.register(name)(lambda: pd.DataFrame({"paper": [1.0], "model": [1.0]}))
        sys.exit(main(["reproduce", "--out", sys.argv[1]]))
        """
    )
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        result = subprocess.run(
            [sys.executable, "-c", script, str(tmp_path)],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=60,
            check=False,
        )
    finally:
        os.close(write_end)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.csv"]


# --- Bad arguments of the Python functions behind the command line -----------------------------


@pytest.mark.parametrize("argv", ["reproduce --out results", ["reproduce", 3], 5])
def test_main_refuses_argv_that_is_not_a_list_of_strings(argv):
    # a single string used to be split into its characters by argparse
    with pytest.raises(TypeError, match="argv must be a list of argument strings or None"):
        main(argv)


def test_main_accepts_any_sequence_of_strings(empty_registry, tmp_path, capsys):
    assert main(("reproduce", "--out", str(tmp_path / "out"))) == 0


@pytest.mark.parametrize("bad, match", [
    ([["1", "2"]], "matrix must be numeric"),
    ([[True, False]], "matrix must be numeric"),
    ([[1.0, 2.0], [3.0]], "matrix must be a numeric 2-D array"),
    ([[None, 1.0]], "matrix must be numeric"),
])
def test_checked_matrix_refuses_what_is_not_a_real_matrix(bad, match):
    # strings of digits and booleans used to be converted to numbers
    with pytest.raises(ValueError, match=match):
        fileio.checked_matrix(bad)


def test_file_writers_name_a_bad_path(tmp_path):
    with pytest.raises(TypeError, match="path must be a file path .*, got int"):
        fileio.write_matrix_csv(3, np.eye(2))
    with pytest.raises(TypeError, match="path must be a file path"):
        fileio.write_temporary(None, np.eye(2))
    with pytest.raises(ValueError, match="matrix must be 2-D"):
        fileio.write_temporary(tmp_path / "x.csv", np.ones(3))
    with pytest.raises(TypeError, match="tmp must be a file path"):
        fileio.replace_into_place(1, tmp_path / "x.csv")
    assert list(tmp_path.iterdir()) == []  # nothing was left behind
    # a str path works as well as a Path (it used to fail with AttributeError)
    tmp = fileio.write_temporary(str(tmp_path / "m.csv"), np.eye(2))
    fileio.replace_into_place(str(tmp), str(tmp_path / "m.csv"))
    np.testing.assert_array_equal(np.loadtxt(tmp_path / "m.csv", delimiter=","), np.eye(2))


def test_registry_functions_name_bad_arguments(empty_registry, tmp_path):
    with pytest.raises(TypeError, match="register a function, got int"):
        reproduce.register("t.csv")(3)
    with pytest.raises(TypeError, match="out_dir must be a folder path, got int"):
        reproduce.existing_tables(3, ["t.csv"])
    with pytest.raises(TypeError, match="names must be a list of table names, got the string"):
        reproduce.existing_tables(tmp_path, "t.csv")
    with pytest.raises(TypeError, match="names must be a list of table names, got int"):
        reproduce.check_out_dir(tmp_path, 3)
    with pytest.raises(ValueError, match="must be a plain file name ending in '.csv'"):
        reproduce.write_table("../t.csv", _tiny_table(), tmp_path)
    with pytest.raises(TypeError, match="out_dir must be a folder path, got NoneType"):
        reproduce.write_table("t.csv", _tiny_table(), None)
    reproduce.register("t.csv")(_tiny_table)
    with pytest.raises(TypeError, match="progress must be callable or None, got str"):
        reproduce.write_tables(tmp_path / "out", progress="print")
    assert not (tmp_path / "out").exists()  # refused before anything was created
    with pytest.raises(TypeError, match="written must be a list of paths, got NoneType"):
        reproduce.Interrupted(None)

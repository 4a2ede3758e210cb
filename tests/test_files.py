"""quatplan.app._files: a file is replaced whole or not at all, also with several writers at
once."""

import threading

import pytest

from quatplan.app._files import atomic_file, is_temporary, temporary_name


def test_text_and_bytes(tmp_path):
    path = tmp_path / "page.html"
    with atomic_file(path) as f:
        f.write("a\nb\n")
    assert path.read_bytes() == b"a\nb\n"  # LF on every platform
    with atomic_file(path, "wb") as f:
        f.write(b"\x89PNG")
    assert path.read_bytes() == b"\x89PNG"
    assert [p.name for p in tmp_path.iterdir()] == ["page.html"]


def test_an_error_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "samples.csv"
    path.write_text("old")
    with pytest.raises(RuntimeError, match="half-way"), atomic_file(path) as f:
        f.write("new, half")
        assert temporary_name(path).exists() and path.read_text() == "old"
        raise RuntimeError("half-way")
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["samples.csv"]


def test_writers_at_the_same_time_do_not_share_a_temporary_file(tmp_path):
    """Two writers of one file, both inside their block at once (as the build and nbval write
    the same figure): each completes, and the file is one writer's content, whole."""
    path = tmp_path / "fig6b-hidden-kink.png"
    both_open = threading.Barrier(2, timeout=10)
    errors = []

    def write(byte):
        try:
            with atomic_file(path, "wb") as f:
                f.write(byte * 1000)
                both_open.wait()
                f.write(byte * 1000)
        except Exception as e:  # noqa: BLE001 -- reported below, in the test's thread
            errors.append(e)

    threads = [threading.Thread(target=write, args=(b,)) for b in (b"a", b"b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert path.read_bytes() in (b"a" * 2000, b"b" * 2000)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


def test_temporary_names():
    from pathlib import Path

    tmp = temporary_name(Path("figures/fig2a-slerp-sphere.png"))
    assert tmp.parent == Path("figures") and is_temporary(tmp)
    assert not is_temporary("figures/fig2a-slerp-sphere.png")
    assert not is_temporary(".pre-commit-config.yaml")


def test_mode_is_checked(tmp_path):
    with (
        pytest.raises(ValueError, match="mode must be 'w' or 'wb', not 'a'"),
        atomic_file(tmp_path / "x", "a"),
    ):
        pass


def test_a_second_writer_in_the_same_thread_is_refused_and_leaves_the_first_alone(tmp_path):
    path = tmp_path / "fig.png"
    with atomic_file(path, "wb") as f:
        f.write(b"first")
        with pytest.raises(FileExistsError), atomic_file(path, "wb"):
            pass
        f.write(b", whole")
    assert path.read_bytes() == b"first, whole"
    assert [p.name for p in tmp_path.iterdir()] == ["fig.png"]

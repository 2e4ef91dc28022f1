"""Atomic writes (issue 17): a reader never sees a partial file, whoever writes it."""
import os
import threading

import numpy as np
import pandas as pd
import pytest

import bumplib as bl
from bumplib import files, ledger


def _ledger(n_rows: int, tag: str) -> bl.Ledger:
    led = bl.Ledger("demo")
    for i in range(n_rows):
        led.claim(f"{tag}{i}", f"Tab. {i}", "quantity " * 8, "m", 1.0 + i, 1.0 + i, 0.05,
                  explanation="a long explanation " * 10)
    return led


def test_a_concurrent_reader_sees_one_whole_file_or_the_other(tmp_path, monkeypatch):
    """Two writers rewrite the same claims CSV (a 900-row and a 300-row ledger, ~0.5 MB and
    ~0.15 MB) while a reader parses it as fast as it can: every read is exactly one of the
    two complete files, never a truncated or mixed one."""
    monkeypatch.setenv(ledger.WRITE_ENV, "1")
    big, small = _ledger(900, "b"), _ledger(300, "s")
    path = big.save(tmp_path)
    texts = {path.read_bytes()}
    small.save(tmp_path)
    texts.add(path.read_bytes())
    assert len(texts) == 2
    stop = threading.Event()
    errors, reads = [], []

    def write(led):
        try:
            for _ in range(40):
                led.save(tmp_path)
        except Exception as e:                        # noqa: BLE001 - reported below
            errors.append(e)

    def read():
        while not stop.is_set():
            data = path.read_bytes()
            reads.append(len(data))
            if data not in texts:
                errors.append(f"partial or mixed file of {len(data)} bytes")
                return
    reader = threading.Thread(target=read)
    writers = [threading.Thread(target=write, args=(led,)) for led in (big, small)]
    reader.start()
    for w in writers:
        w.start()
    for w in writers:
        w.join()
    stop.set()
    reader.join()
    assert not errors, errors[:3]
    assert len(reads) > 10
    df = pd.read_csv(path)
    assert len(df) in (300, 900)
    assert not [p.name for p in tmp_path.rglob("*.tmp")]       # no temporary files left


def test_replacing_keeps_the_old_file_when_the_writer_fails(tmp_path):
    target = tmp_path / "claims.csv"
    files.write_text(target, "old\n")
    with pytest.raises(RuntimeError):
        with files.replacing(target) as fh:
            fh.write("half of the new")
            raise RuntimeError("disk full")
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["claims.csv"]
    with pytest.raises(ValueError, match="mode"):
        with files.replacing(target, "a"):
            pass


def test_new_files_get_ordinary_permissions_and_old_ones_keep_theirs(tmp_path):
    umask = os.umask(0)
    os.umask(umask)
    new = files.write_bytes(tmp_path / "new.bin", b"\x00\x01")
    assert new.stat().st_mode & 0o777 == 0o666 & ~umask
    old = tmp_path / "old.txt"
    old.write_text("x")
    old.chmod(0o640)
    files.write_text(old, "y\r\n")                     # line ends written as given
    assert old.stat().st_mode & 0o777 == 0o640 and old.read_bytes() == b"y\r\n"


def test_figures_reports_and_recordings_are_written_atomically(tmp_path, monkeypatch):
    """Every writer of the library goes through bumplib.files (checked by replacing
    os.replace: each file must arrive by it, from a temporary name in its folder)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    arrived = []
    real = os.replace

    def spy(src, dst):
        arrived.append((os.path.dirname(src), os.fspath(dst)))
        real(src, dst)
    monkeypatch.setattr(os, "replace", spy)
    monkeypatch.setenv(ledger.WRITE_ENV, "1")
    monkeypatch.setattr(ledger, "repo_root", lambda: tmp_path)
    monkeypatch.setattr(bl.plotting, "repo_root", lambda: tmp_path)
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    png = bl.plotting.savefig(fig, "demo", "line")
    plt.close(fig)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    csv = _ledger(3, "a").save()
    report = ledger.write_report()
    assert "| demo | 3 |" in report.read_text()
    written = {dst for _, dst in arrived}
    for p in (png, csv, report):
        assert os.fspath(p) in written
    assert all(src == os.path.dirname(dst) for src, dst in arrived)


def test_synthetic_recordings_are_written_atomically(tmp_path, monkeypatch):
    """synthetic.generate writes each file with bumplib.files (no simulation needed)."""
    calls = []
    monkeypatch.setattr(bl.synthetic, "simulate_all", lambda scs=None: ["result"])
    monkeypatch.setattr(bl.synthetic, "render",
                        lambda res: {"x.synthetic.csv": b"t [s]\n", "x.json": b"{}\n"})
    real = files.write_bytes
    monkeypatch.setattr(files, "write_bytes", lambda p, d: calls.append(p) or real(p, d))
    paths = bl.synthetic.generate(tmp_path)
    assert sorted(p.name for p in paths) == ["x.json", "x.synthetic.csv"] and len(calls) == 2
    assert np.all([p.read_bytes() for p in paths])

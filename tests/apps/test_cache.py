"""The one cache: keys follow the producing code's contents, pruning, broken entries.

The stand's tables are keyed on the source of the code that reads the engines and
measures them: a copy of the package is edited and the key must change with the
stand's code and the reader it imports, and not with code that takes no part.
"""

import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from stand_cache import recipe

from autopilot.aircraft import load
from autopilot.aircraft.propulsion import tables
from autopilot.aircraft.propulsion.entry import cache_files, load_propulsion, locate
from autopilot.aircraft.propulsion.xml import read_propulsion
from autopilot.apps.cli import main
from autopilot.core import cache

PKG = Path(__file__).resolve().parents[2] / "autopilot"
DAY = 86400.0


def _copy(tmp_path) -> Path:
    copy = tmp_path / "autopilot"
    shutil.copytree(PKG, copy, ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    return copy


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def test_an_edit_to_the_stand_or_its_reader_is_a_new_table_key(tmp_path):
    copy = _copy(tmp_path)
    spec = read_propulsion(*locate("c172p"))
    files, rec = cache_files(spec), recipe("c172p").to_dict()
    key = tables.cache_key(files, rec, "1.3.3", package_dir=copy)
    assert key == tables.cache_key(files, rec, "1.3.3")      # a copy: the same sources
    produced = {p.relative_to(copy).as_posix()
                for p in cache.module_files(tables.PRODUCERS, copy)}
    assert {"aircraft/propulsion/stand.py", "aircraft/propulsion/xml.py",
            "aircraft/xml/tree.py", "aircraft/xml/tables.py", "core/units.py"} <= produced
    assert not any(p.startswith(("control/", "flight/", "plots/")) for p in produced)
    # code that measures nothing: the same key
    _edit(copy / "control" / "mpc" / "inlmpc.py", '"""', '"""An edit. ')
    _edit(copy / "aircraft" / "propulsion" / "kernel.py", '"""', '"""An edit. ')
    assert tables.cache_key(files, rec, "1.3.3", package_dir=copy) == key
    # the stand's settling loop, then the reader it is handed the engines by
    stand = copy / "aircraft" / "propulsion" / "stand.py"
    _edit(stand, "import math\n", "import math  # edited\n")
    edited = tables.cache_key(files, rec, "1.3.3", package_dir=copy)
    assert edited != key
    _edit(copy / "aircraft" / "xml" / "tree.py", '"""', '"""An edit. ')
    assert tables.cache_key(files, rec, "1.3.3", package_dir=copy) not in (key, edited)


def _entry(folder: Path, name: str, age_days: float, size: int = 10) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "__pycache__").mkdir(exist_ok=True)
    files = [folder / f"{name}.py", folder / "__pycache__" / f"{name}.f-3.py312.nbi"]
    t = time.time() - age_days * DAY
    for f in files:
        f.write_bytes(b"x" * size)
        os.utime(f, (t, t))
    return files


def test_pruning_removes_stale_entries_keeps_fresh_ones_and_fits_a_budget(tmp_path):
    root = tmp_path / "cache"
    old = _entry(root / "aircraft", "c172p_model_aaa", 40.0)
    mid = _entry(root / "aircraft", "c172p_model_bbb", 10.0, size=1000)
    new = _entry(root / "propulsion", "c172p_tables_ccc", 1.0, size=1000)
    found = {e.name: e for e in cache.entries(root)}
    assert set(found) == {"c172p_model_aaa", "c172p_model_bbb", "c172p_tables_ccc"}
    assert found["c172p_model_bbb"].size == 2000 and len(found["c172p_model_bbb"].files) == 2
    assert [e.name for e in cache.prune(30.0, root_dir=root, dry_run=True)] == [
        "c172p_model_aaa"]
    assert all(f.exists() for f in old)                            # a dry run
    gone = cache.prune(30.0, root_dir=root)
    assert [e.name for e in gone] == ["c172p_model_aaa"]
    assert not any(f.exists() for f in old) and all(f.exists() for f in mid + new)
    # a budget of 3 kB: the least recently used goes first
    gone = cache.prune(None, max_bytes=3000, root_dir=root)
    assert [e.name for e in gone] == ["c172p_model_bbb"]
    assert all(f.exists() for f in new)
    # a use refreshes an entry; a module's use is a stamp beside it, the module untouched
    # (numba and Python stamp their compiled code by its time)
    mtime = new[0].stat().st_mtime
    cache.mark_used(new[0])
    assert new[0].stat().st_mtime == mtime
    assert {e.name: e for e in cache.entries(root)}["c172p_tables_ccc"].last_used > mtime + DAY / 2


def test_a_write_prunes_its_folder_of_entries_unused_for_the_default_age(tmp_path):
    folder = tmp_path / "cache" / "aircraft"
    stale = _entry(folder, "old_limits_aaa", cache.MAX_AGE_DAYS + 1.0)
    recent = _entry(folder, "old_limits_bbb", cache.MAX_AGE_DAYS - 1.0)
    path = cache.write_atomic(folder / "c172p_limits_ccc.json", "{}")
    assert path.read_text() == "{}" and not any(f.exists() for f in stale)
    assert all(f.exists() for f in recent)
    assert not list(folder.glob("*.tmp"))


def test_the_cache_command_lists_prunes_and_refuses_a_negative_age(tmp_path, monkeypatch,
                                                                    capsys):
    monkeypatch.setenv(cache.ENV, str(tmp_path / "cache"))
    _entry(tmp_path / "cache" / "aircraft", "c172p_model_aaa", 40.0)
    assert main(["cache"]) == 0
    out = capsys.readouterr().out
    assert "1 entries" in out and "c172p_model_aaa" in out and "40.0 d" in out
    assert main(["cache", "prune", "--days", "30"]) == 0
    assert "deleted 1 entries" in capsys.readouterr().out
    assert cache.entries() == []
    assert main(["cache", "prune", "--days", "-1"]) == 2
    assert "--days and --max-mb must be >= 0" in capsys.readouterr().err


def test_a_corrupt_table_or_module_is_built_again(tmp_path, monkeypatch):
    root = tmp_path / "cache"
    first = load_propulsion("t6texan2", cache_root=root)
    (path,) = cache.folder("propulsion", root).glob("t6texan2_tables_*.npz")
    path.write_bytes(path.read_bytes()[:100])                 # a half-written file
    assert tables.load(path) is None
    again = load_propulsion("t6texan2", cache_root=root)
    assert again.tables.meta["seconds"] != first.tables.meta["seconds"]   # measured
    assert np.array_equal(again.tables.engines[0].thrust_n, first.tables.engines[0].thrust_n)
    assert tables.load(path) is not None                      # and stored again
    monkeypatch.setenv(cache.ENV, str(root))
    ac = load("c172p")
    module = ac.compile().path
    text = module.read_text()
    module.write_text(text[: len(text) // 2])                 # a broken module
    assert load("c172p").compile().path == module and module.read_text() == text


def test_a_key_is_the_contents_not_the_names(tmp_path):
    a, b = tmp_path / "a.xml", tmp_path / "b" / "a.xml"
    b.parent.mkdir()
    a.write_text("<x/>")
    b.write_text("<x/>")
    assert cache.key(files=[a]) == cache.key(files=[b]) == cache.key(files=[a, a])
    b.write_text("<y/>")
    assert cache.key(files=[a]) != cache.key(files=[b])
    assert cache.key(parts=["1"]) != cache.key(parts=["2"])
    with pytest.raises(ValueError, match="not a module"):
        cache.module_files(["autopilot.no_such_module"])

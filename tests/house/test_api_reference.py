"""docs/api.md is the API reference of the code as it is (tools/api_reference.py).

The page is written again in memory from the package's docstrings and must equal the
file; the writer is also fed a copy of the package with a function added, a summary
changed and a module gone, and each must show on the page.
"""

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "tools" / "api_reference.py"


def _tool():
    spec = importlib.util.spec_from_file_location("api_reference", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_docs_api_md_is_up_to_date_with_the_code():
    page = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    assert page == _tool().render(), "docs/api.md is stale: python tools/api_reference.py"


def test_the_page_lists_every_package_and_module_with_its_public_names():
    page = _tool().render()
    assert "## `autopilot.control.mpc`" in page
    assert "### `autopilot.control.mpc.settings`" in page
    assert "- class `INLMPC`: " in page
    assert "- `wrap_pi()`: " in page
    assert "_json_safe" not in page and "_QPForm" not in page   # private: not listed
    assert page.index("## `autopilot.core`") < page.index("## `autopilot.model`") \
        < page.index("## `autopilot.apps`")          # the layers, bottom up
    assert len(page.encode()) < 120_000               # summaries only


def test_an_edit_to_the_code_shows_on_the_page(tmp_path):
    tool = _tool()
    pkg = tmp_path / "autopilot"
    shutil.copytree(ROOT / "autopilot", pkg, ignore=shutil.ignore_patterns("__pycache__"))
    before = tool.render(pkg)
    assert before == tool.render()
    with open(pkg / "core" / "units.py", "a", encoding="utf-8") as f:
        f.write('\n\ndef furlongs(x):\n    """Metres in furlongs.\n\n    More.\n    """\n')
    (pkg / "core" / "events.py").write_text('"""Nothing happens."""\n', encoding="utf-8")
    (pkg / "core" / "interrupts.py").unlink()
    after = tool.render(pkg)
    assert "- `furlongs()`: Metres in furlongs.\n" in after
    assert "### `autopilot.core.events`\n\nNothing happens.\n" in after
    assert "class `Events`" in before and "class `Events`" not in after
    assert "autopilot.core.interrupts" in before and "autopilot.core.interrupts" not in after


def test_check_exits_1_on_a_stale_page_and_0_on_a_fresh_one(tmp_path):
    stale = tmp_path / "api.md"
    stale.write_text(_tool().render().replace("wrap_pi", "wrap_pie"), encoding="utf-8")
    out = subprocess.run([sys.executable, str(TOOL), "--check", "--out", str(stale)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 1 and "out of date" in out.stderr
    subprocess.run([sys.executable, str(TOOL), "--out", str(stale)], check=True,
                   capture_output=True, timeout=60)
    out = subprocess.run([sys.executable, str(TOOL), "--check", "--out", str(stale)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr

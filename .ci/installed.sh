#!/usr/bin/env bash
# CI, second part: the package as a user installs it.  `pip install .` (not editable)
# into a fresh virtual environment, then, from a folder outside the checkout: a copied
# mission flown, the quick bench, and a paced flight with JSBSim's outputs set up
# (FlightGear's UDP packets and JSBSim's own CSV log): docs/development.md, "Installing,
# and the entry points".
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d "${TMPDIR:-/tmp}/autopilot-installed-XXXXXX")"
trap 'rm -rf "$work"' EXIT
unset PYTHONPATH MPLBACKEND   # nothing of the checkout, no backend chosen for the package
# built from a copy of the checkout's files (tracked and new, not ignored): a build/ left
# in the checkout by an earlier build cannot bring deleted modules into the wheel
mkdir "$work/src"
git -C "$repo" ls-files -z --cached --others --exclude-standard \
    | (cd "$repo" && xargs -0 cp --parents -t "$work/src")
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet "$work/src"
export PATH="$work/venv/bin:$PATH"
cd "$work"
checks=0
step() { echo "installed: $*"; checks=$((checks + 1)); }

step "the package imported is the installed one, with its data"
python - <<'PY'
import pathlib
import autopilot
from autopilot.core.datafiles import checkout_root, data_dir
where = pathlib.Path(autopilot.__file__).resolve()
assert "site-packages" in where.parts, where
assert checkout_root() is None, checkout_root()
for name in ("jsbsim_data", "missions"):
    assert data_dir(name).is_relative_to(where.parent / "_data"), data_dir(name)
assert (data_dir("missions") / "climb.yaml").is_file()
PY

step "autopilot fly: a mission copied out of the checkout, cut to 10 s"
python - "$repo/missions/climb.yaml" ten.yaml <<'PY'
import sys
import yaml
mission = yaml.safe_load(open(sys.argv[1]))
mission["legs"][0]["end"] = {"duration_s": 10}
yaml.safe_dump(mission, open(sys.argv[2], "w"), sort_keys=False)
PY
autopilot fly ten.yaml --out fly --quiet
test -s fly/flight.csv && test -s fly/summary.json && ls fly/plots/*.png >/dev/null

step "autopilot bench --quick: the missions it flies come with the package"
autopilot bench --quick --out bench >bench.txt
python -c "import json; r = json.load(open('bench/bench.json')); assert r['code']['commit'] == 'installed', r['code']"

step "autopilot fly --realtime: a paced flight streaming to FlightGear, with JSBSim's CSV"
autopilot fly ten.yaml --out paced --quiet --no-plots --realtime 5 \
    --flightgear 127.0.0.1:5599 --plant-log
python - <<'PY'
import json
summary = json.load(open("paced/summary.json"))
assert summary["realtime"], summary.get("realtime")
rows = open("paced/plant.csv").read().splitlines()
assert len(rows) > 1000, len(rows)   # 10 s at JSBSim's 120 Hz
PY
echo "installed: $checks passed, 0 failed"   # set -e: a failed check stops before this

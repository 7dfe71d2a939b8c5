"""``autopilot compare`` on a short log: parts 0 to 5, the model's acceptance guards, errors.

One short comparison (a 30 s piece of the tour flown by the real INL-MPC and JSBSim,
100 envelope states, 10 start states) feeds most tests; it runs in ~20 s on 2 cores.
The model's derivative and mode guards are checked on its summary, so a model
regression fails here through the same code path ``autopilot compare`` prints.  The
guards' verdicts are also fed figures that must fail (over the limit, NaN, missing).
"""

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
from flown import without_progress

from autopilot.apps import cli
from autopilot.apps.compare import core
from autopilot.apps.compare.derivatives import derivative_guard, sample_ranges, sample_states
from autopilot.apps.compare.guards import guard, guard_lines, guards_pass, same_sign, within
from autopilot.apps.compare.modes import modal, mode_comparison
from autopilot.apps.compare.names import ACCEL_KEYS, NAMED_MODES, PARTS, STATE_KEYS
from autopilot.apps.compare.scenario import Scenario, parse_trim, trim_comparison
from autopilot.apps.compare.table import format_table
from autopilot.core.errors import AutopilotError
from autopilot.flight import fly
from autopilot.mission import load_mission

TOUR = Path(__file__).resolve().parents[2] / "missions" / "tour.yaml"


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    base = tmp_path_factory.mktemp("compare")
    fly(load_mission(TOUR), base / "flight", plots=False, stop_after_s=30.0)
    out = base / "out"
    lines = []
    summary = core.run_compare(out, base / "flight", n_envelope=100, seed=11,
                               max_log_states=30, max_starts=10, progress=lines.append)
    summary["_progress"] = lines
    return out, summary


def test_writes_all_six_parts_and_their_plots(result):
    out, summary = result
    on_disk = json.loads((out / "summary.json").read_text())
    for part in PARTS:
        assert part in on_disk, part
    assert set(summary["plots"]) == {
        "derivatives.png", "prediction.png", "modes.png", "simplifications.png",
        "response_thtl.png", "response_de.png", "response_da.png", "response_dr.png"}
    for name in summary["plots"]:
        assert (out / "plots" / name).stat().st_size > 10_000, name
    assert "set_state" in on_disk["plant_initialization"]
    assert "rpm" in on_disk["plant_initialization"]


def test_derivative_mismatch_within_the_model_issue_guards(result):
    _, s = result
    for where in ("envelope", "log"):
        acc = s["derivatives"][where]["accelerations"]
        for k in ("udot_mps2", "vdot_mps2", "wdot_mps2"):
            assert acc[k]["median"] < 0.1 and acc[k]["p95"] < 0.5, (where, k, acc[k])
        for k in ("pdot_radps2", "qdot_radps2", "rdot_radps2"):
            assert acc[k]["median"] < 0.02 and acc[k]["p95"] < 0.1, (where, k, acc[k])
    assert s["derivatives"]["envelope"]["n"] == 100
    assert s["derivatives"]["log"]["n"] == 30
    assert s["guards_ok"] is True


def test_modes_agree_with_fglinearization_at_35_45_55(result):
    _, s = result
    assert [m["vt_mps"] for m in s["modes"]] == [35.0, 45.0, 55.0]
    for m in s["modes"]:
        for name in ("short_period", "phugoid", "dutch_roll", "roll"):
            ours, theirs = complex(*m[name]["model"]), complex(*m[name]["jsbsim"])
            assert abs(abs(ours) - abs(theirs)) < 0.10 * abs(theirs), (m["vt_mps"], name)
            assert np.sign(ours.real) == np.sign(theirs.real), (m["vt_mps"], name)
        assert abs(m["spiral"]["model"][0] - m["spiral"]["jsbsim"][0]) < 0.01, m["vt_mps"]


def test_modes_are_compared_by_natural_frequency_and_damping_ratio(result):
    """The phugoid at 35 m/s: omega_n within 0.5 %, its damping ratio 0.067 against
    JSBSim's 0.109 (docs/compare.md); each figure from its definition, and its line's
    only verdicts are those of its guards (omega_n, the stability)."""
    _, s = result
    assert s["modes"][0]["vt_mps"] == 35.0
    ph = s["modes"][0]["phugoid"]
    ours, theirs = complex(*ph["model"]), complex(*ph["jsbsim"])
    fm, fj = ph["figures"]["model"], ph["figures"]["jsbsim"]
    assert fm["omega_n_radps"] == pytest.approx(abs(ours))
    assert fm["zeta"] == pytest.approx(-ours.real / abs(ours))
    assert ph["omega_n_rel_err"] == pytest.approx((abs(ours) - abs(theirs)) / abs(theirs))
    assert ph["zeta_err"] == pytest.approx(fm["zeta"] - fj["zeta"])
    assert abs(ph["omega_n_rel_err"]) < 0.005
    assert 0.05 < fm["zeta"] < 0.08 and 0.09 < fj["zeta"] < 0.12, (fm, fj)
    assert set(ph["guards"]) == {"omega_n", "stability"} and ph["ok"] is True
    roll = s["modes"][1]["roll"]
    assert roll["figures"]["model"]["tau_s"] == pytest.approx(-1.0 / roll["model"][0])
    assert 0.15 < roll["figures"]["jsbsim"]["tau_s"] < 0.2   # -1 / -5.73
    table = format_table(s)
    row = next(ln for ln in table.splitlines() if ln.split()[:2] == ["35", "phugoid"])
    assert f"zeta {fm['zeta']:.3f} / {fj['zeta']:.3f}" in row
    assert "FAIL" not in row and "outside" not in table
    assert "largest zeta difference: phugoid at 35 m/s" in table


def test_modal_figures_of_a_known_second_order_system():
    """x'' + 2 zeta wn x' + wn^2 x = 0 as a 2x2 matrix: its eigenvalues give back wn and
    zeta; a first-order mode its time constant (negative when it diverges)."""
    for wn, zeta in ((2.0, 0.3), (0.28, 0.09), (5.9, 0.61)):
        A = np.array([[0.0, 1.0], [-wn * wn, -2.0 * zeta * wn]])
        z = max(np.linalg.eigvals(A), key=lambda v: v.imag)
        f = modal(z)
        assert f["omega_n_radps"] == pytest.approx(wn, rel=1e-12)
        assert f["zeta"] == pytest.approx(zeta, rel=1e-12)
        sigma, wd = z.real, z.imag
        assert f["zeta"] == pytest.approx(-sigma / math.hypot(sigma, wd))
    assert modal(complex(np.linalg.eigvals(np.array([[-0.5]]))[0]))["tau_s"] == 2.0
    assert modal(0.1 + 0j)["tau_s"] == pytest.approx(-10.0)


def _modes(**pairs):
    """Named modes as AircraftModel.modes returns them, from (sigma, wd) pairs."""
    base = {"short_period": (-3.6, 4.7), "phugoid": (-0.025, 0.275),
            "dutch_roll": (-0.41, 2.04), "roll": (-5.73, 0.0), "spiral": (-0.0105, 0.0)}
    base.update(pairs)
    return {k: complex(*v) for k, v in base.items() if v is not None}


def test_a_mode_guard_fed_a_failing_figure_fails_and_the_total_follows(result):
    jsb = _modes()
    same = mode_comparison(_modes(), jsb)
    assert all(same[n]["ok"] for n in NAMED_MODES) and same["score"] == 0.0
    # the phugoid's omega_n 12 % high: its omega_n guard fails, on its own line
    wn = abs(jsb["phugoid"]) * 1.12
    fast = mode_comparison(_modes(phugoid=(-0.025, math.sqrt(wn ** 2 - 0.025 ** 2))), jsb)
    assert fast["phugoid"]["guards"]["omega_n"]["ok"] is False
    assert fast["phugoid"]["guards"]["stability"]["ok"] is True
    assert fast["phugoid"]["ok"] is False and fast["score"] == pytest.approx(1.2)
    # damped the other way: the stability guard fails
    assert mode_comparison(_modes(dutch_roll=(0.41, 2.04)), jsb)["dutch_roll"][
        "guards"]["stability"]["ok"] is False
    # NaN and missing fail, and their score is infinite
    for bad in (_modes(roll=(math.nan, 0.0)), _modes(spiral=None), _modes(phugoid=None)):
        cmp_ = mode_comparison(bad, jsb)
        assert not all(cmp_[n]["ok"] for n in NAMED_MODES) and cmp_["score"] == math.inf
    # in a whole summary: the table's line says FAIL beside the figure, the last line
    # and the exit code's verdict follow
    _, s = result
    s = copy.deepcopy(s)
    s["modes"][0] = {**s["modes"][0], "phugoid": fast["phugoid"]}
    s["guards"] = guard_lines(s["trim"], {w: derivative_guard(s["derivatives"][w])
                                          for w in ("envelope", "log")}, s["modes"])
    assert not guards_pass(s["guards"])
    table = format_table(s)
    row = next(ln for ln in table.splitlines() if ln.split()[:2] == ["35", "phugoid"])
    assert "+12.0 % FAIL" in row, row
    assert table.splitlines()[-1] == ("guards: FAIL, 1 of 54: 35 m/s "
                                      "phugoid omega_n")


def test_a_mode_trim_that_failed_fails_its_guards_in_the_table(result):
    """A speed of part 4 where a side does not trim is kept with its modes missing:
    its nine guard lines fail and the table says why."""
    _, s = result
    s = copy.deepcopy(s)
    s["modes"][2] = {"vt_mps": 55.0, "h_m": 1000.0, "error": "cannot trim c172p at vt = "
                     "55.0 m/s, h = 1000 m", **mode_comparison({}, {})}
    s["guards"] = guard_lines(s["trim"], {w: derivative_guard(s["derivatives"][w])
                                          for w in ("envelope", "log")}, s["modes"])
    bad = [g["name"] for g in s["guards"] if not g["ok"]]
    assert len(bad) == 9 and all(n.startswith("55 m/s ") for n in bad), bad
    table = format_table(s)
    assert "  55 no trim: cannot trim c172p at vt = 55.0 m/s" in table
    row = next(ln for ln in table.splitlines() if ln.split()[:2] == ["55", "phugoid"])
    assert row.count("FAIL") == 2 and "wn - / - rad/s" in row, row
    assert "FAIL, 9 of 54" in table.splitlines()[-1]


def test_guard_verdicts_fail_over_the_limit_nan_and_missing():
    assert within(0.029, 0.03) and not within(0.03, 0.03) and within(0.03, 0.03, True)
    for bad in (0.031, math.nan, math.inf, None, "0.01"):
        assert not within(bad, 0.03, inclusive=True), bad
        assert guard(bad, 0.03)["ok"] is False
    assert same_sign(-0.02, -0.03) and not same_sign(-0.02, 0.03)
    assert not same_sign(math.nan, -0.03) and not same_sign(None, -0.03)
    stats = {"accelerations": {k: {"median": 0.001, "p95": 0.002} for k in ACCEL_KEYS}}
    assert all(v["ok"] for k, v in derivative_guard(stats).items() if k != "score")
    stats["accelerations"]["qdot_radps2"]["median"] = math.nan
    del stats["accelerations"]["udot_mps2"]
    g = derivative_guard(stats)
    assert g["qdot_radps2_median"]["ok"] is False and g["udot_mps2_p95"]["ok"] is False
    assert g["score"] == math.inf
    trim = {"guards": {"thtl": guard(0.031, 0.03, True), "de_deg": guard(0.1, 0.5, True),
                       "alpha_deg": guard(0.1, 0.3, True)}}
    lines = guard_lines(trim, {"envelope": g, "log": g}, [])
    assert [ln["name"] for ln in lines if not ln["ok"]][:1] == ["trim thtl"]
    assert not guards_pass(lines) and not guards_pass([])
    assert not guards_pass(guard_lines(None, {"envelope": g, "log": g}, []))


def test_every_part_reports_its_progress_in_order(result):
    _, s = result
    lines = s["_progress"]
    for i, part in enumerate(PARTS):
        start = [ln for ln in lines if ln.startswith(f"compare: part {i} of 0-5, {part}: ")]
        done = [ln for ln in start if " done in " in ln]
        # part 0 (a second) says it is done only: when it fails, its error is the one line
        assert len(start) == (1 if i == 0 else 2) and len(done) == 1, (part, lines)
    assert lines[0].startswith("compare: part 0 of 0-5, trim: model and JSBSim at 1000 m, "
                               "45 m/s (derived cruise): done in ")
    assert len(lines) == 11
    # parts 0, 1, 2, ... run, print and are stored in that order
    order = [int(ln.split()[2]) for ln in lines]
    assert order == sorted(order) and sorted(set(order)) == list(range(len(PARTS))), order
    assert s["parts"] == list(PARTS) == ["trim", "derivatives", "prediction",
                                         "responses", "modes", "simplifications"]
    keys = list(s)
    assert [keys.index(p) for p in PARTS] == sorted(keys.index(p) for p in PARTS)
    timed = [k[:-2] for k in s["timings_s"] if k.endswith("_s") and not k.endswith("cpu_s")]
    assert timed == ["setup", *PARTS, "plots"], timed
    table = format_table(s)
    at = [table.index(f"\n{i}. ") for i in range(len(PARTS))]
    assert at == sorted(at)


def test_help_and_docs_count_the_parts():
    from autopilot.apps.compare import HELP

    assert f"parts 0-{len(PARTS) - 1}: {', '.join(PARTS)}" in HELP
    assert cli.COMMANDS["compare"].help == HELP
    doc = (Path(__file__).resolve().parents[2] / "docs" / "compare.md").read_text()
    assert "five parts" not in doc.lower() and "## The six parts (0-5)" in doc


def test_compare_imports_flow_one_way():
    """No module of autopilot.apps.compare is in an import circle, function-level imports
    included (core imported plots and plots imported core once)."""
    import ast

    pkg = Path(core.__file__).resolve().parent
    mods = {f"autopilot.apps.compare.{p.stem}": p for p in pkg.glob("*.py")
            if p.stem != "__init__"}
    graph = {}
    for name, path in mods.items():
        graph[name] = {n.module for n in ast.walk(ast.parse(path.read_text()))
                       if isinstance(n, ast.ImportFrom) and n.module in mods}

    def reaches(a, b, seen=()):
        return any(n == b or (n not in seen and reaches(n, b, seen + (n,)))
                   for n in graph[a])
    assert graph["autopilot.apps.compare.core"] >= {"autopilot.apps.compare.plots",
                                               "autopilot.apps.compare.guards"}
    assert graph["autopilot.apps.compare.table"] >= {"autopilot.apps.compare.guards"}
    circles = [m for m in mods if reaches(m, m)]
    assert circles == [], circles


def test_jsbsim_modes_are_labelled_as_reference_measured(result):
    # docs/jsbsim-c172p.md "Modes at 45 m/s": short period -3.61 +- 4.68j, Dutch roll
    # -0.41 +- 2.04j, phugoid -0.024 +- 0.277j, roll -5.73, spiral -0.0105 -- the
    # labelling of JSBSim's own matrix must land each of them under its name
    _, s = result
    m45 = s["modes"][1]
    want = {"short_period": -3.61 + 4.68j, "dutch_roll": -0.41 + 2.04j,
            "phugoid": -0.024 + 0.277j, "roll": -5.73 + 0j, "spiral": -0.0105 + 0j}
    for name, z in want.items():
        got = complex(*m45[name]["jsbsim"])
        assert abs(got - z) < 0.03 * abs(z) + 0.003, (name, got, z)


def test_prediction_starts_exact_and_stays_within_a_typical_deviation(result):
    _, s = result
    p = s["prediction"]
    assert p["n_starts"] == 10
    assert p["lookahead_s"][0] == 0.0 and abs(p["lookahead_s"][-1] - 10.0) < 1e-9
    assert len(p["lookahead_s"]) == 21
    for k in STATE_KEYS:
        assert p["rms"][k][0] < 1e-6, k          # both start at the logged state
        assert p["plant_vs_log"]["rms"][k][0] < 1e-6, k
    assert p["rms"]["h_m"][-1] > p["rms"]["h_m"][2] > 0.0   # errors grow with look-ahead
    # the 12-state error at 10 s stays well inside one typical deviation (x_typ)
    assert p["worst_at_horizon"]["rms_over_typ"] < 0.5, p["worst_at_horizon"]
    assert p["score"] < 0.3


def test_responses_move_both_sides_the_same_way(result):
    # docs/jsbsim-c172p.md "Signs": +elevator gives q < 0 (nose down), +aileron (S-L) left roll,
    # +throttle speeds up and climbs; model and plant must both move, in the same direction
    _, s = result
    r = s["responses"]
    t = np.array(r["de"]["step"]["t_s"])
    k = int(np.argmin(np.abs(t - 2.0)))
    for side in ("model", "plant"):
        assert r["de"]["step"][side]["q_dps"][k] < -0.5, side
        assert r["da"]["step"][side]["p_dps"][k] < -0.5, side
        assert r["thtl"]["step"][side]["vt_mps"][int(np.argmin(np.abs(t - 5.0)))] > 0.5
        assert r["thtl"]["step"][side]["h_m"][-1] > 20.0, side   # and climbs
    assert r["de"]["step"]["rms_diff"]["q_dps"] < 0.2
    # the model has no engine lag (docs/jsbsim-c172p.md, Propulsion: t63 ~ 1.5 s): it speeds
    # up first
    thtl = r["thtl"]["step"]
    assert thtl["model"]["vt_mps"][k] > thtl["plant"]["vt_mps"][k] + 0.1


def test_every_simplification_is_measured_and_the_guards_can_fail(result):
    _, s = result
    simp = s["simplifications"]
    assert set(simp["options"]) == {"alpha_dot", "propwash", "prop_torque", "gyroscopic",
                                    "p_factor", "thrust_offset", "rotation_inflow",
                                    "tip_mach", "engine_lag"}
    # the controller's engine-lag state matters for the prediction only
    lag = simp["options"]["engine_lag"]
    assert lag["cost"]["derivatives"] == 0.0 and lag["cost"]["modes"] == 0.0
    assert lag["cost"]["prediction"] > 0.0
    # docs/jsbsim-c172p.md, Aerodynamics: Cmadot is ~37 % of the pitch damping, so without
    # alpha-dot the envelope derivative guard fails and the short period moves
    assert simp["options"]["alpha_dot"]["score"]["derivatives"] > 1.0
    assert simp["options"]["alpha_dot"]["cost"]["modes"] > 0.0
    # docs/jsbsim-c172p.md, Propulsion: prop torque ~0.11 rad/s^2 of roll at trim -- beyond
    # the median guard
    assert simp["options"]["prop_torque"]["derivatives_log"]["pdot_radps2"]["median"] > 0.02
    assert simp["base_score"]["derivatives"] < 1.0 and simp["base_score"]["modes"] < 1.0
    for part, name in simp["costliest"].items():
        assert simp["options"][name]["cost"][part] == max(
            o["cost"][part] for o in simp["options"].values())


def test_table_prints_every_part(result):
    _, s = result
    table = format_table(s)
    for head in ("0. trim", "1. derivative", "2. prediction", "3. step", "4. modes",
                 "5. simplif"):
        assert head in table
    assert len(s["guards"]) == 3 + 24 + 27 and all(g["ok"] for g in s["guards"])
    assert table.splitlines()[-1] == "guards: all 54 pass"
    assert s["guards_ok"] is True


def test_log_without_flight_csv_is_a_one_line_error(tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    code = cli.main(["compare", "--log", str(empty), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "has no flight.csv" in err
    assert not (tmp_path / "o").exists()   # nothing ran


def test_short_log_and_existing_summary_are_refused(tmp_path, capsys):
    run = tmp_path / "short"
    run.mkdir()
    cols = ("t_s",) + STATE_KEYS + ("thtl", "de_deg", "da_deg", "dr_deg")
    row = [0.0, 45.0] + [0.0] * 10 + [1000.0, 0.6, 0.0, 0.0, 0.0]
    lines = [",".join(cols)] + [",".join(str(v) for v in [0.5 * i] + row[1:])
                                for i in range(5)]
    (run / "flight.csv").write_text("\n".join(lines) + "\n")
    assert cli.main(["compare", "--log", str(run), "--out", str(tmp_path / "o")]) == 2
    assert "longer than the horizon" in capsys.readouterr().err
    done = tmp_path / "done"
    done.mkdir()
    (done / "summary.json").write_text("{}")
    assert cli.main(["compare", "--log", str(run), "--out", str(done)]) == 2
    assert "already holds a summary.json" in capsys.readouterr().err


def test_cli_exit_code_says_whether_the_guards_pass(result, tmp_path, capsys, monkeypatch):
    """0 when every guard line passes (a real short run), 1 when one fails."""
    out, _ = result
    flight = out.parent / "flight"
    assert cli.main(["compare", "--log", str(flight), "--out", str(tmp_path / "ok"),
                     "--samples", "10", "--starts", "2"]) == 0
    cap = capsys.readouterr()
    assert "guards: all 54 pass" in cap.out
    # a line per part as it starts and ends, on stderr (it printed nothing for 12 s)
    assert "compare: part 1 of 0-5, derivatives: 10 envelope" in cap.err
    assert "compare: part 5 of 0-5, simplifications: done in " in cap.err
    assert "compare:" not in cap.out
    # the breakdown of the run's time, as the docs quote it
    times = next(ln for ln in cap.out.splitlines() if ln.startswith("time (wall / cpu"))
    for part in ("setup", "part 0 trim", "part 1 derivatives", "part 4 modes", "plots",
                 "total"):
        assert part in times, times
    # The same command when one guard's figure is over its limit (as a regressed
    # model's would be): the verdict comes from guard(), the exit code follows it.
    real = core.run_compare

    def regressed(*args, **kwargs):
        summary = real(*args, **kwargs)
        summary["guards"][0].update(guard(0.05, 0.03, inclusive=True))
        return summary

    monkeypatch.setattr(core, "run_compare", regressed)
    assert cli.main(["compare", "--log", str(flight), "--out", str(tmp_path / "bad"),
                     "--samples", "10", "--starts", "2"]) == 1
    cap = capsys.readouterr()
    assert "fails the model's acceptance guards" in cap.err
    assert "guards: FAIL, 1 of 54: trim thtl" in cap.out


def test_trim_parses_and_bad_values_are_one_line(tmp_path, capsys):
    assert parse_trim("vt_mps=60,h_m=1500") == {"vt_mps": 60.0, "h_m": 1500.0}
    assert parse_trim(" h_m = 1200 ") == {"h_m": 1200.0}
    bad = {"vt_mps=abc": "is not a positive number", "h_m=-5": "is not a positive number",
           "vt_mps=nan": "is not a positive number", "foo=1": "is not key=value",
           "60": "is not key=value", "vt_mps=40,vt_mps=45": "given twice",
           "vt_mps=300": "outside the c172p's envelope; allowed 32.7..73.7 m/s",
           "h_m=90000": "outside the c172p's envelope"}
    for value, why in bad.items():
        code = cli.main(["compare", "--trim", value, "--out", str(tmp_path / "o")])
        err = without_progress(capsys.readouterr().err)
        assert code == 2, value
        assert err.count("\n") == 1 and why in err and "--trim" in err, (value, err)
    assert not (tmp_path / "o").exists()   # nothing ran
    with pytest.raises(AutopilotError, match="allowed: --trim vt_mps=V,h_m=H"):
        parse_trim("vt_mps=")


def test_a_derived_cruise_that_does_not_trim_says_so_in_one_line(tmp_path, capsys):
    """The c310's derived cruise (1000 m, 75 m/s) does not trim in JSBSim: one line with
    the hint, before the tour is flown; at --trim vt_mps=70,h_m=1500 both sides trim."""
    code = cli.main(["compare", "--aircraft", "c310", "--out", str(tmp_path / "o")])
    # the c310's first-use notice may come first on a cold cache: a progress line, not
    # part of the error
    lines = [ln for ln in capsys.readouterr().err.splitlines()
             if not ln.startswith("autopilot: first use of")]
    err = "\n".join(lines) + "\n"
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("autopilot: error:"), err
    assert "c310's derived cruise point (1000 m, 75 m/s) does not trim" in err
    assert "--trim vt_mps=V,h_m=H" in err
    assert not (tmp_path / "o" / "flight").exists()
    sc = Scenario.of("c310", trim=parse_trim("vt_mps=70,h_m=1500"))
    assert (sc.trim_h_m, sc.cruise_vt_mps, sc.given) == (1500.0, 70.0, True)
    assert sc.derived_cruise == (1000.0, 75.0)
    trim = trim_comparison(sc.model(), sc.plant(tmp_path / "p"), sc.trim_h_m,
                                sc.cruise_vt_mps)
    assert trim["jsbsim"]["thtl"] > 0.3 and trim["vt_mps"] == 70.0
    tour = sc.tour()
    assert tour["initial"]["h_m"] == 1500.0 and tour["initial"]["vt_mps"] == 70.0
    assert all(leg["setpoints"]["vt_mps"] == 70.0 for leg in tour["legs"])


def test_trim_is_used_by_every_part_and_recorded(result, tmp_path):
    out, _ = result
    s = core.run_compare(tmp_path / "t", out.parent / "flight", n_envelope=10, seed=1,
                         max_log_states=5, max_starts=2, plots=False,
                         trim={"vt_mps": 50.0, "h_m": 1200.0})
    on_disk = json.loads((tmp_path / "t" / "summary.json").read_text())
    assert on_disk["trim_point"] == {"h_m": 1200.0, "vt_mps": 50.0, "source": "--trim",
                                     "derived_cruise": {"h_m": 1000.0, "vt_mps": 45.0}}
    assert (s["trim"]["h_m"], s["trim"]["vt_mps"]) == (1200.0, 50.0)
    assert [(m["vt_mps"], m["h_m"]) for m in s["modes"]] == [(40.0, 1200.0), (50.0, 1200.0),
                                                            (60.0, 1200.0)]
    assert s["derivatives"]["envelope"]["ranges"]["h_m"] == [400.0, 3200.0]
    # the responses start from each side's trim at that point: no deviation at t = 0
    # and the throttle step climbs
    thtl = s["responses"]["thtl"]["step"]
    assert thtl["model"]["h_m"][0] == 0.0 and thtl["plant"]["h_m"][-1] > 10.0
    assert "aircraft c172p, trim point 1200 m, 50 m/s (--trim)" in format_table(s)


def test_the_trim_guards_pass_on_the_aircraft_and_fail_on_another(tmp_path):
    """Part 0: the c172p's model trims as JSBSim's c172p does (the trim guards), and the
    same model against the c182 (another aircraft's plant) fails them."""
    from autopilot.plant import JSBSimPlant

    model = Scenario.of("c172p").model()
    same = trim_comparison(model, JSBSimPlant("c172p", run_dir=tmp_path / "a"),
                                1000.0, 45.0)
    assert same["ok"], same["diff"]
    assert abs(same["diff"]["thtl"]) < 0.005 and abs(same["diff"]["de_deg"]) < 0.05
    other = trim_comparison(model, JSBSimPlant("c182", run_dir=tmp_path / "b"),
                                 1000.0, 45.0)
    assert not other["ok"] and not other["guards"]["thtl"]["ok"], other["diff"]  # +0.043


def test_the_scenario_follows_the_aircraft():
    """Trims and samples at each aircraft's own cruise point and envelope."""
    c172 = Scenario.of("c172p")
    assert (c172.trim_h_m, c172.cruise_vt_mps, c172.mode_trims_mps) == (1000.0, 45.0,
                                                                        (35.0, 45.0, 55.0))
    jet = Scenario.of("737")
    assert jet.trim_h_m == 3000.0 and jet.mode_trims_mps == (130.0, 160.0, 195.0)
    r = sample_ranges(jet.limits)
    assert r["vt_mps"][0] > 100.0 and r["h_m"] == (2200.0, 5000.0)
    X, _ = sample_states(50, 1, jet.limits)
    assert X[:, 0].min() >= r["vt_mps"][0] and X[:, 11].max() <= 5000.0

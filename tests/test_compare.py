"""``autopilot compare`` on a short log: the five parts, the model issue's guards, errors.

One short comparison (a 30 s piece of the tour flown by the real INL-MPC and JSBSim,
100 envelope states, 10 start states) feeds every test; it runs in ~20 s on 2 cores.
The model's derivative and mode guards are checked on its summary, so a model
regression fails here through the same code path ``autopilot compare`` prints.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from autopilot import cli
from autopilot.compare import core
from autopilot.flight import fly
from autopilot.mission import load_mission

TOUR = Path(__file__).resolve().parent.parent / "missions" / "tour.yaml"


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


def test_writes_all_five_parts_and_their_plots(result):
    out, summary = result
    on_disk = json.loads((out / "summary.json").read_text())
    for part in ("derivatives", "prediction", "responses", "modes", "simplifications"):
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


def test_modes_are_compared_by_frequency_and_damping(result):
    """The phugoid at 35 m/s: magnitude within 0.1 %, but its real part -0.020 against
    JSBSim's -0.032 (docs/compare.md); the table said 0.0 % before issue 19."""
    _, s = result
    ph = s["modes"][0]["phugoid"]
    assert s["modes"][0]["vt_mps"] == 35.0
    ours, theirs = complex(*ph["model"]), complex(*ph["jsbsim"])
    assert ph["rel_err_magnitude"] < 0.005
    assert ph["rel_err_damping"] == pytest.approx(abs(ours.real - theirs.real)
                                                  / abs(theirs.real))
    assert ph["rel_err_damping"] > 0.3 and ph["damping_within_limit"] is False
    assert ph["damping_ratio"]["model"] == pytest.approx(-ours.real / abs(ours))
    assert ph["ok"] is True  # the model issue's guard is on the magnitude
    sp = s["modes"][1]["short_period"]
    assert sp["rel_err_damping"] < 0.01 and sp["damping_within_limit"] is True
    table = core.format_table(s)
    row = next(ln for ln in table.splitlines() if ln.split()[:2] == ["35", "phugoid"])
    assert f"{100 * ph['rel_err_damping']:.1f}%" in row
    assert "damping off by 10 % or more (outside the guard): phugoid at 35 m/s" in table


def test_every_part_reports_its_progress(result):
    _, s = result
    lines = s["_progress"]
    for part in ("part 0 trim", "part 1/5 derivatives", "part 2/5 prediction",
                 "part 3/5 responses", "part 4/5 modes", "part 5/5 simplifications"):
        start = [ln for ln in lines if ln.startswith(f"compare: {part}: ")]
        done = [ln for ln in lines if ln.startswith(f"compare: {part}: done in ")]
        assert len(start) == 2 and len(done) == 1, (part, lines)
    assert len(lines) == 12


def test_compare_imports_flow_one_way():
    """No module of autopilot.compare is in an import circle, function-level imports
    included (core imported plots and plots imported core before issue 19)."""
    import ast

    pkg = Path(core.__file__).resolve().parent
    mods = {f"autopilot.compare.{p.stem}": p for p in pkg.glob("*.py")
            if p.stem != "__init__"}
    graph = {}
    for name, path in mods.items():
        graph[name] = {n.module for n in ast.walk(ast.parse(path.read_text()))
                       if isinstance(n, ast.ImportFrom) and n.module in mods}

    def reaches(a, b, seen=()):
        return any(n == b or (n not in seen and reaches(n, b, seen + (n,)))
                   for n in graph[a])
    assert graph["autopilot.compare.core"] >= {"autopilot.compare.plots",
                                               "autopilot.compare.table"}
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
    for k in core.STATE_KEYS:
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
    table = core.format_table(s)
    for head in ("1. derivative", "2. prediction", "3. step", "4. modes", "5. simplif"):
        assert head in table
    assert "guards (issues 6 and 21): all pass" in table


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
    cols = ("t_s",) + core.STATE_KEYS + ("thtl", "de_deg", "da_deg", "dr_deg")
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
    """0 when the model meets its guards (a real short run), 1 when it does not."""
    out, _ = result
    flight = out.parent / "flight"
    assert cli.main(["compare", "--log", str(flight), "--out", str(tmp_path / "ok"),
                     "--samples", "10", "--starts", "2"]) == 0
    cap = capsys.readouterr()
    assert "guards (issues 6 and 21): all pass" in cap.out
    # a line per part as it starts and ends, on stderr (it printed nothing for 12 s)
    assert "compare: part 1/5 derivatives: 10 envelope" in cap.err
    assert "compare: part 5/5 simplifications: done in " in cap.err
    assert "compare:" not in cap.out
    # The same command on a summary whose guards fail (as a regressed model's would).
    real = core.run_compare

    def regressed(*args, **kwargs):
        summary = real(*args, **kwargs)
        summary["guards_ok"] = False
        return summary

    monkeypatch.setattr(core, "run_compare", regressed)
    assert cli.main(["compare", "--log", str(flight), "--out", str(tmp_path / "bad"),
                     "--samples", "10", "--starts", "2"]) == 1
    assert "fails the model issue's guards" in capsys.readouterr().err


def test_the_trim_guards_pass_on_the_aircraft_and_fail_on_another(tmp_path):
    """Part 0: the c172p's model trims as JSBSim's c172p does (issue 21's guards), and the
    same model against the c182 (another aircraft's plant) fails them."""
    from autopilot.plant import JSBSimPlant

    model = core.Scenario.of("c172p").model()
    same = core.trim_comparison(model, JSBSimPlant("c172p", run_dir=tmp_path / "a"),
                                1000.0, 45.0)
    assert same["ok"], same["diff"]
    assert abs(same["diff"]["thtl"]) < 0.005 and abs(same["diff"]["de_deg"]) < 0.05
    other = core.trim_comparison(model, JSBSimPlant("c182", run_dir=tmp_path / "b"),
                                 1000.0, 45.0)
    assert not other["ok"] and not other["guards"]["thtl"]["ok"], other["diff"]  # +0.043


def test_the_scenario_follows_the_aircraft():
    """Trims and samples at each aircraft's own cruise point and envelope."""
    c172 = core.Scenario.of("c172p")
    assert (c172.trim_h_m, c172.cruise_vt_mps, c172.mode_trims_mps) == (1000.0, 45.0,
                                                                        (35.0, 45.0, 55.0))
    jet = core.Scenario.of("737")
    assert jet.trim_h_m == 3000.0 and jet.mode_trims_mps == (130.0, 160.0, 195.0)
    r = core.sample_ranges(jet.limits)
    assert r["vt_mps"][0] > 100.0 and r["h_m"] == (2200.0, 5000.0)
    X, _ = core.sample_states(50, 1, jet.limits)
    assert X[:, 0].min() >= r["vt_mps"][0] and X[:, 11].max() <= 5000.0

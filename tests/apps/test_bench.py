"""The benchmark tool (``autopilot bench``) and the equality of the two QP forms on the real C172.

No test here asserts a time: timings depend on the machine and its load.  The bench
test checks that a ``--quick`` run produces complete, valid JSON whose figures are
finite (and positive where a time or a count must be).
"""

import json
import math

import numpy as np
import pytest
from flown import without_progress

from autopilot.apps import bench, cli
from autopilot.control.mpc import INLMPC, MPCSettings, Target
from autopilot.core.states import BETA, NU, NX, PHI, PSI, VT, H
from autopilot.model import model_for


def _positive(v):
    return isinstance(v, (int, float)) and math.isfinite(v) and v > 0


def _finite_numbers(obj, path="$"):
    """Every number in a JSON tree, with its path; fails on null or non-finite."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _finite_numbers(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _finite_numbers(v, f"{path}[{i}]")
    elif isinstance(obj, bool) or isinstance(obj, str):
        return
    else:
        assert obj is not None, f"{path} is null (a NaN or inf figure)"
        assert math.isfinite(obj), path
        yield path, obj


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    bench.run_bench(out, quick=True, argv=["autopilot", "bench", "--quick"])
    return json.loads((out / "bench.json").read_text())


def test_quick_bench_writes_complete_finite_json(quick_report):
    r = quick_report
    numbers = dict(_finite_numbers({k: v for k, v in r.items()
                                    if k not in ("loadavg_before", "loadavg_after")}))
    assert numbers  # the walk itself checks every number is finite (no null)
    m = r["machine"]
    assert m["cpu"] and m["cores"] >= 1 and m["python"] and m["numpy"] and m["osqp"]
    assert len(r["loadavg_before"]) == 3 and len(r["loadavg_after"]) == 3
    assert r["command"] == ["autopilot", "bench", "--quick"]

    (name, p), = r["paper"].items()
    assert name.startswith("climb")
    assert p["steps"] == 120 and p["fallbacks"] == 0
    for key in ("median", "p95", "max"):
        assert _positive(p["mpc_ms"][key])
    assert p["mpc_ms"]["median"] <= p["mpc_ms"]["p95"] <= p["mpc_ms"]["max"]
    assert 1 <= p["iterations"]["mean"] <= 3
    for part in ("rollout", "linearize", "condense", "qp"):
        assert _positive(p["split_ms"][part]["median"]), part
        assert _positive(p["split_ms"][part]["p95"]), part
    assert _positive(p["osqp_iter_per_step"]["median"])
    assert abs(sum(p["split_share"].values()) - 1.0) < 1e-9

    q = r["realtime"][name]
    assert q["exit_code"] == 0 and q["sim_s"] == pytest.approx(60.0)
    for key in ("process_wall_s", "loop_wall_s", "rtf_process", "rtf_loop"):
        assert _positive(q[key]), key
    assert q["process_wall_s"] > q["loop_wall_s"]  # start-up is included

    h = r["horizon"]
    for form in ("condensed", "sparse"):
        runs = h["runs"][form]
        assert [x["hp"] for x in runs] == [10, 20] and [x["hc"] for x in runs] == [7, 17]
        for x in runs:
            assert x["steps"] == 120 and x["fallbacks"] == 0
            assert _positive(x["mpc_ms"]["median"]) and _positive(x["split_ms"]["qp"]["median"])
            assert _positive(x["osqp_ms_per_iteration"])
            assert x["qp_size"]["variables"] > 0 and x["qp_size"]["nnz_A"] > 0
        for key in ("step", "qp"):
            assert math.isfinite(h["exponent"][form][key])
    assert "profile" not in r


def test_quick_bench_checks_the_plans_with_a_bank_limit_binding(quick_report):
    """Part 5 (bounds that bind): the first 30 s of heading-bank30, where the 30 deg bank limit
    binds; every applied control against a twin's eps 1e-8 solve of the same step."""
    (name, c), = quick_report["constrained"]["missions"].items()
    assert name == "heading-bank30" and c["steps"] == 60 and c["fallbacks"] == 0
    assert c["u_vs_eps1e-8_of_range"]["max"] < 1e-4        # measured 1.9e-6; floor 1e-3
    assert c["plan_bound_excess_of_range"] < 1e-6          # the plan honours box and rates
    assert c["osqp_iter_per_qp"]["p99"] <= 300             # measured 155 (was 3780)
    assert c["qps"] >= c["steps"]


def test_table_prints_every_part(quick_report):
    text = bench.format_table(quick_report)
    for needle in ("machine:", "1. per step", "2. real-time factor", "fitted exponent",
                   "condensed", "sparse", "5. bounds binding", "heading-bank30"):
        assert needle in text


def test_fit_exponent_recovers_a_power_law():
    hp = np.array([10, 20, 40, 80])
    assert bench.fit_exponent(hp, 3.0 * hp**1.5) == pytest.approx(1.5)
    assert math.isnan(bench.fit_exponent([10], [1.0]))


@pytest.mark.parametrize("argv, needle", [
    (["--horizons", "3,10"], "--horizons"),
    (["--horizons", "ten"], "--horizons"),
    (["--missions", "no-such-mission"], "--missions"),
    (["--missions", "climb,climb"], "twice"),
    (["--missions", ","], "--missions"),
    (["--constrained", "no-such-mission"], "--constrained"),
])
def test_bad_input_is_one_line_exit_2(argv, needle, capsys, tmp_path):
    assert cli.main(["bench", "--out", str(tmp_path / "b")] + argv) == 2
    err = without_progress(capsys.readouterr().err)
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err
    assert not (tmp_path / "b" / "bench.json").exists()


def test_out_that_is_a_file_is_refused(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert cli.main(["bench", "--quick", "--out", str(f)]) == 2
    assert "not a directory" in without_progress(capsys.readouterr().err)


# ---------------------------------------------------------------------------------
# condensed and sparse QP: the same plan on a real C172 step
# ---------------------------------------------------------------------------------

def _paper_climb_target():
    """The paper's climb: 1000 -> 1500 m at 45 m/s, wings level, heading 0."""
    x_sp = np.zeros(NX)
    x_sp[VT], x_sp[H] = 45.0, 1500.0
    q = np.zeros(NX)
    q[[VT, BETA, PHI, PSI, H]] = 10.0
    return Target(x_sp=x_sp, q=q, r=np.full(NU, 0.1))


def test_sparse_and_condensed_give_the_same_plan_on_a_c172_step():
    """One INL-MPC step from trim (45 m/s, 1000 m) with the paper's climb target.

    The LTI version is in tests/control/test_mpc_linear.py; this one is the real model: the
    rollout, the Jacobians along it and the paper's bounds (state bounds soft).  Both
    forms run at the controller's default OSQP settings (coarse ADMM plus polishing),
    so this checks the formulations and the solve the controller actually flies.
    """
    model = model_for("c172p")
    x0, u0 = model.trim(vt_mps=45.0, h_m=1000.0)
    target = _paper_climb_target()
    diags = {}
    for form in ("condensed", "sparse"):
        s = MPCSettings(qp_form=form)
        _, diags[form] = INLMPC(model, s).step(x0, u0, target)
        assert diags[form].qp_status == "solved" and not diags[form].fallback
    s = MPCSettings()
    u_range = s.u_max - s.u_min
    a, b = diags["condensed"], diags["sparse"]
    assert a.iterations == b.iterations
    err = np.max(np.abs(a.u_plan - b.u_plan) / u_range)
    assert err < 1e-4, err
    # The plan moves: the comparison is not between two copies of the trim.
    assert np.max(np.abs(a.u_plan - u0) / u_range) > 1e-3

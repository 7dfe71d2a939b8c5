"""Regenerate ``autopilot/model/c172.yaml`` from the installed JSBSim wheel.

Everything the controller's c172 model knows about the aircraft comes from here:

* the airframe (geometry, mass, CG, inertia, aero reference point, thrust line) and
  every aerodynamic coefficient and table, read from the wheel's
  ``aircraft/c172p/c172p.xml``; the propeller (diameter, Ixx, CT(J), CP(J), P-factor)
  from ``engine/prop_75in2f.xml``;
* the engine's steady rpm over (throttle, axial airspeed, altitude), MEASURED by
  running the wheel's JSBSim with the airframe frozen until the engine/propeller
  power balance settles (the piston engine's power law lives in JSBSim's C++, not in
  the XML), with the mixture leaned as the plant does (mixture = P/P_SL).

Usage::

    python tools/extract_c172_data.py            # XML part; keep the committed rpm table
    python tools/extract_c172_data.py --engine   # also re-measure the rpm table (~1 min)
    python tools/extract_c172_data.py --check    # exit 1 if the XML part disagrees

``extract_xml_data()`` returns the XML part as a dict; tests/test_model_data.py runs it
in memory and compares it with the committed file.
"""

from __future__ import annotations

import argparse
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

FT = 0.3048                # m per ft (exact)
IN = 0.0254                # m per inch (exact)
LB = 0.45359237            # kg per lbm (exact)
SLUG = 14.593902937        # kg per slug (JSBSim FGJSBBase: slugtolb * lbtokg)
SLUGFT2 = SLUG * FT * FT   # kg m^2 per slug ft^2
P_SL_PSF = 2117.0     # psf: the plant's mixture reference (autopilot/plant/engine.py, after c172x)

OUT = Path(__file__).resolve().parent.parent / "autopilot" / "model" / "c172.yaml"


def _root_dir() -> Path:
    import jsbsim

    return Path(jsbsim.get_default_root_dir())


def _val(el) -> float:
    return float(el.text.split()[0])


def _table(func_el, keep_col: float | None = None):
    """Read a JSBSim <table> (1-D, or the column keep_col of a 2-D table)."""
    tab = func_el.find(".//table")
    rows = [r.split() for r in tab.find("tableData").text.strip().splitlines() if r.strip()]
    if len(tab.findall("independentVar")) == 1:
        return [float(r[0]) for r in rows], [float(r[1]) for r in rows]
    cols = [float(c) for c in rows[0]]
    j = cols.index(keep_col) + 1
    return [float(r[0]) for r in rows[1:]], [float(r[j]) for r in rows[1:]]


def _location(el) -> list[float]:
    f = IN if el.get("unit", "IN").upper() == "IN" else FT
    return [float(el.find(a).text) * f for a in ("x", "y", "z")]


def extract_xml_data(root_dir: Path | None = None) -> dict:
    """Read every number the model uses from the wheel's c172p and propeller XML.

    Returns
    -------
    dict
        The ``airframe``, ``aero`` and ``propeller`` sections of c172.yaml: each
        entry carries ``value`` (or ``x``/``y`` for tables), SI units and ``source``.
    """
    root_dir = root_dir or _root_dir()
    acf = root_dir / "aircraft" / "c172p" / "c172p.xml"
    tree = ET.parse(acf).getroot()
    src = "c172p.xml"

    # ---- metrics -------------------------------------------------------------------
    met = tree.find("metrics")
    airframe = {
        "S_m2": {"value": _val(met.find("wingarea")) * FT * FT,
                 "source": f"{src} metrics/wingarea"},
        "b_m": {"value": _val(met.find("wingspan")) * FT, "source": f"{src} metrics/wingspan"},
        "cbar_m": {"value": _val(met.find("chord")) * FT, "source": f"{src} metrics/chord"},
        "aero_rp_m": {"value": _location(met.find("location[@name='AERORP']")),
                      "source": f"{src} metrics/location AERORP (structural x aft, y right, z up)"},
    }

    # ---- mass balance: empty mass + point masses + fuel tanks (JSBSim FGMassBalance
    # adds point-mass and tank inertias about the total CG to the empty inertia, with
    # no parallel-axis shift of the empty inertia itself) ------------------------------
    mb = tree.find("mass_balance")
    masses = [(_val(mb.find("emptywt")) * LB, _location(mb.find("location[@name='CG']")))]
    for pm in mb.findall("pointmass"):
        masses.append((_val(pm.find("weight")) * LB, _location(pm.find("location"))))
    for tank in tree.find("propulsion").findall("tank"):
        masses.append((_val(tank.find("contents")) * LB, _location(tank.find("location"))))
    m_tot = sum(m for m, _ in masses)
    cg = [sum(m * r[i] for m, r in masses) / m_tot for i in range(3)]
    ixx = _val(mb.find("ixx")) * SLUGFT2
    iyy = _val(mb.find("iyy")) * SLUGFT2
    izz = _val(mb.find("izz")) * SLUGFT2
    ixz_s = 0.0  # integral of x z dm in structural axes; body x z = structural x z
    for m, r in masses[1:]:
        dx, dy, dz = (r[i] - cg[i] for i in range(3))
        ixx += m * (dy * dy + dz * dz)
        iyy += m * (dx * dx + dz * dz)
        izz += m * (dx * dx + dy * dy)
        ixz_s += m * dx * dz
    msrc = f"{src} mass_balance (emptywt, CG, ixx/iyy/izz, pointmass) + propulsion/tank contents"
    airframe.update({
        "mass_kg": {"value": m_tot, "source": msrc},
        "cg_m": {"value": cg, "source": msrc + " (structural frame)"},
        "Jx_kgm2": {"value": ixx, "source": msrc},
        "Jy_kgm2": {"value": iyy, "source": msrc},
        "Jz_kgm2": {"value": izz, "source": msrc},
        "Jxz_kgm2": {"value": ixz_s, "source": msrc + " (Stevens-Lewis sign: +int x z dm)"},
    })

    # ---- aerodynamics ----------------------------------------------------------------
    aero_el = tree.find("aerodynamics")
    funcs = {f.get("name").split("/")[-1]: f for f in aero_el.iter("function")}
    aero = {}

    def const(name):
        f = funcs[name]
        v = [float(e.text) for e in f.find("product").findall("value")]
        aero[name] = {"value": v[-1],
                      "source": f"{src} aerodynamics function aero/coefficient/{name}"}

    def table(name, col=None, what=""):
        x, y = _table(funcs[name], col)
        colnote = f", column {what} = {col:g}" if col is not None else ""
        aero[name] = {"x": x, "y": y,
                      "source": f"{src} aerodynamics aero/coefficient/{name} table{colnote}"}

    for name in ("CDo", "CDDe", "CDbeta", "CYdr", "CLDe", "CLadot", "CLq", "Clp", "ClDa",
                 "Cldr", "Cmo", "Cmalpha", "Cmq", "Cmadot", "Cmde", "Cnp", "Cnr", "Cnda",
                 "Cndr"):
        const(name)
    table("CDwbh", 0.0, "flap-pos-deg")
    table("CYb", 0.0, "flap-pos-deg")
    table("CYp", 0.0, "flap-pos-deg")
    table("CYr", 0.0, "flap-pos-deg")
    table("CLwbh", 0.0, "stall-hyst-norm (pre-stall)")
    table("Clb")
    table("Clr", 0.0, "flap-pos-deg")
    table("Cnb")

    # ---- propeller and thrust line -----------------------------------------------------
    thr = tree.find("propulsion/engine/thruster")
    prop_file = thr.get("file")
    ptree = ET.parse(root_dir / "engine" / f"{prop_file}.xml").getroot()
    psrc = f"engine/{prop_file}.xml"
    ptabs = {t.get("name"): t for t in ptree.findall("table")}

    def ptable(name):
        rows = [r.split() for r in ptabs[name].find("tableData").text.strip().splitlines()]
        return {"x": [float(r[0]) for r in rows], "y": [float(r[1]) for r in rows],
                "source": f"{psrc} table {name} (active, not the commented-out one)"}

    dia = ptree.find("diameter")
    dia_m = float(dia.text) * (IN if dia.get("unit", "IN").upper() == "IN" else FT)
    propeller = {
        "location_m": {"value": _location(thr.find("location")),
                       "source": f"{src} propulsion/engine/thruster/location (structural)"},
        "sense": {"value": float(thr.find("sense").text),
                  "source": f"{src} thruster/sense (+1: clockwise seen from behind)"},
        "p_factor": {"value": float(thr.find("p_factor").text),
                     "source": f"{src} thruster/p_factor (acting-location shift, inch/rad)"},
        "diameter_m": {"value": dia_m, "source": f"{psrc} diameter"},
        "ixx_kgm2": {"value": float(ptree.find("ixx").text) * SLUGFT2, "source": f"{psrc} ixx"},
        "C_THRUST": ptable("C_THRUST"),
        "C_POWER": ptable("C_POWER"),
    }
    return {"airframe": airframe, "aero": aero, "propeller": propeller}


def measure_engine_rpm(thtl_bp, u_bp, h_bp) -> dict:
    """Measure JSBSim's steady engine rpm on a (throttle, axial speed, altitude) grid.

    The airframe is frozen (FGPropagate and FGAccelerations disabled) at zero alpha
    and beta, so the axial air speed equals the true airspeed; the engine runs until
    the rpm changes by less than 0.005 rpm in 0.5 s.  Mixture = P/P_SL.
    """
    import jsbsim

    jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.FATAL))
    fdm = jsbsim.FGFDMExec(str(_root_dir()))
    fdm.set_debug_level(0)
    fdm.load_model("c172p")
    fdm["ic/h-sl-ft"] = 1000.0 / FT
    fdm["ic/vt-fps"] = 45.0 / FT
    fdm.run_ic()
    fdm["fcs/mixture-cmd-norm"] = 1.0
    fdm["propulsion/magneto_cmd"] = 3
    fdm["propulsion/set-running"] = -1
    fdm.run()
    fdm["simulation/models/FGPropagate/enabled"] = 0
    fdm["simulation/models/FGAccelerations/enabled"] = 0
    pm = fdm.get_property_manager()
    rpm_node = pm.get_node("propulsion/engine/engine-rpm")
    rpm = []
    for h in h_bp:
        plane = []
        for u in u_bp:
            fdm["ic/h-sl-ft"] = h / FT
            fdm["ic/u-fps"] = u / FT
            fdm["ic/v-fps"] = 0.0
            fdm["ic/w-fps"] = 0.0
            fdm.run_ic()
            fdm["fcs/mixture-cmd-norm"] = min(1.0, fdm["atmosphere/P-psf"] / P_SL_PSF)
            row = []
            for t in thtl_bp:
                fdm["fcs/throttle-cmd-norm"] = t
                # the manifold-pressure lag makes the rpm start slowly: run 3 s first,
                # then 0.5 s blocks until a block changes the rpm by < 0.005
                for _ in range(360):
                    fdm.run()
                last = rpm_node.get_double_value()
                for _ in range(100):
                    for _ in range(60):
                        fdm.run()
                    now = rpm_node.get_double_value()
                    if abs(now - last) < 0.005:
                        break
                    last = now
                row.append(round(now, 3))
            plane.append(row)
        rpm.append(plane)
    return {
        "h_m": list(h_bp), "u_mps": list(u_bp), "thtl": list(thtl_bp),
        "rpm": rpm,
        "source": (f"measured: JSBSim {jsbsim.__version__} c172p, airframe frozen, engine "
                   "settled, mixture = P/P_SL (tools/extract_c172_data.py --engine); "
                   "rpm[h][u][thtl]"),
    }


ENGINE_GRID = {
    "thtl": [round(0.05 * i, 2) for i in range(21)],
    "u_mps": [10.0 + 5.0 * i for i in range(16)],
    "h_m": [0.0 + 500.0 * i for i in range(10)],
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engine", action="store_true", help="re-measure the rpm table")
    ap.add_argument("--check", action="store_true", help="compare only; exit 1 on mismatch")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    data = extract_xml_data()
    old = yaml.safe_load(args.out.read_text()) if args.out.exists() else {}
    if args.check:
        bad = [k for k in data if old.get(k) != data[k]]
        print("c172.yaml agrees with the wheel" if not bad else f"c172.yaml differs in {bad}")
        return 1 if bad else 0
    if args.engine or "engine" not in old:
        data["engine"] = measure_engine_rpm(ENGINE_GRID["thtl"], ENGINE_GRID["u_mps"],
                                            ENGINE_GRID["h_m"])
    else:
        data["engine"] = old["engine"]
    header = ("# c172p data for autopilot.model (SI units). GENERATED by\n"
              "# tools/extract_c172_data.py from the installed jsbsim wheel: do not edit.\n")
    args.out.write_text(header + yaml.safe_dump(data, sort_keys=False, width=100))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

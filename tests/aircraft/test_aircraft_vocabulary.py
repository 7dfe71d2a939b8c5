"""Every operator of the vocabulary, in JSBSim and in the translation, on one function.

A c172p variant carries an extra rolling-moment function whose value exercises every
operator the translator supports (and a 3-D table); JSBSim flies it, and the
translated function (numpy) and the compiled code must give JSBSim's value.
"""

import numpy as np
import pytest
from aircraft_live import (
    aero_cache,  # noqa: F401 - a fixture
    alpha_dot,
    gear_of,
    inputs_of,
    live_state,
    state_vector,
)

from autopilot.aircraft import load
from autopilot.aircraft.aero.evaluate import forces_moments, values_from
from autopilot.aircraft.locate import wheel_root

C172 = (wheel_root() / "aircraft" / "c172p" / "c172p.xml").read_text()
A = "<p>aero/alpha-rad</p>"
B = "<p>aero/beta-rad</p>"
P = "<p>velocities/p-aero-rad_sec</p>"

TERMS = [
    f"<sin>{A}</sin>", f"<cos>{B}</cos>", f"<tan>{A}</tan>", f"<asin>{B}</asin>",
    f"<acos>{B}</acos>", f"<atan>{P}</atan>", f"<atan2>{A}{B}</atan2>",
    f"<abs>{B}</abs>", f"<pow><sum><v>1.5</v>{A}</sum><v>2.5</v></pow>",
    f"<sqrt><abs>{P}</abs></sqrt>", f"<exp>{A}</exp>",
    f"<ln><sum><v>2</v>{A}</sum></ln>", f"<log2><sum><v>2</v>{B}</sum></log2>",
    f"<log10><sum><v>3</v>{P}</sum></log10>", f"<quotient>{A}<sum><v>1</v>{B}</sum></quotient>",
    f"<difference>{A}{B}{P}</difference>", f"<min>{A}{B}<v>0.01</v></min>",
    f"<max>{A}{B}{P}</max>", f"<avg>{A}{B}{P}</avg>", f"<sign>{B}</sign>",
    f"<floor><product><v>100</v>{A}</product></floor>",
    f"<ceil><product><v>100</v>{B}</product></ceil>",
    f"<fmod><product><v>100</v>{A}</product><v>0.7</v></fmod>",
    f"<mod><product><v>1000</v>{A}</product><v>7</v></mod>",
    f"<fraction><product><v>10</v>{A}</product></fraction>",
    f"<integer><product><v>10</v>{B}</product></integer>",
    f"<toradians><product><v>10</v>{A}</product></toradians>",
    f"<todegrees>{B}</todegrees>", "<pi/>",
    f"<lt>{A}{B}</lt>", f"<le>{A}<v>0.02</v></le>", f"<gt>{A}{B}</gt>",
    f"<ge>{P}<v>0</v></ge>", f"<eq>{A}{A}</eq>", f"<nq>{A}{B}</nq>",
    f"<and><gt>{A}<v>-1</v></gt><lt>{B}<v>1</v></lt></and>",
    f"<or><gt>{A}<v>1</v></gt><lt>{B}<v>1</v></lt></or>",
    f"<not><gt>{A}<v>1</v></gt></not>",
    f"<ifthen><gt>{B}<v>0</v></gt>{A}{P}</ifthen>",
    "<switch><v>1</v><v>5</v><v>7</v><v>9</v></switch>",
    f"<interpolate1d>{A}<v>-0.1</v><v>1</v><v>0</v><v>2</v><v>0.2</v><v>5</v></interpolate1d>",
    f"<roundmultiple><product><v>100</v>{A}</product><v>3</v></roundmultiple>",
]
TABLE3 = """<table>
    <independentVar lookup="row">aero/alpha-rad</independentVar>
    <independentVar lookup="column">aero/beta-rad</independentVar>
    <independentVar lookup="table">velocities/p-aero-rad_sec</independentVar>
    <tableData breakPoint="-0.1">
               -0.1   0.1
        -0.1    1.0   2.0
         0.2    3.0   4.0
    </tableData>
    <tableData breakPoint="0.3">
               -0.2   0.0   0.2
        -0.2    5.0   6.0   7.0
         0.1    8.0   9.0  10.0
         0.3   11.0  12.0  13.0
    </tableData>
</table>"""
FUNCTION = ('<function name="aero/coefficient/vocabulary">\n<product>\n'
            "<p>aero/qbar-psf</p><p>metrics/Sw-sqft</p><v>1e-4</v>\n<sum>\n"
            + "\n".join(TERMS) + "\n" + TABLE3 + "\n</sum>\n</product>\n</function>\n")
TERM_NAMES = [t[1:t.index(">")].rstrip("/") for t in TERMS]


@pytest.fixture(scope="module")
def vocab(tmp_path_factory):
    root = tmp_path_factory.mktemp("vocab")
    d = root / "c172vocab"
    d.mkdir()
    text = C172.replace('<axis name="ROLL">', '<axis name="ROLL">\n' + FUNCTION, 1)
    (d / "c172vocab.xml").write_text(text)
    ac = load(d)
    return ac, live_state("c172vocab", 1000, 45, frozen=gear_of(ac), aircraft_dir=root)


def test_every_operator_is_in_the_function():
    assert set(TERM_NAMES) >= {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "abs",
                               "pow", "sqrt", "exp", "ln", "log2", "log10", "quotient",
                               "difference", "min", "max", "avg", "sign", "floor", "ceil",
                               "fmod", "mod", "fraction", "integer", "toradians",
                               "todegrees", "pi", "lt", "le", "gt", "ge", "eq", "nq",
                               "and", "or", "not", "ifthen", "switch", "interpolate1d",
                               "roundmultiple"}


def test_the_translation_equals_jsbsim(vocab):
    ac, fdm = vocab
    v = values_from(ac.aero, inputs_of(ac.aero, fdm), adot=alpha_dot(fdm))
    name = "aero/coefficient/vocabulary"
    assert abs(fdm[name]) > 1.0
    assert float(v[name]) == pytest.approx(fdm[name], rel=1e-9)


def test_the_compiled_code_equals_the_evaluator(vocab, aero_cache):  # noqa: F811
    ac, fdm = vocab
    c = ac.compile()
    rng = np.random.default_rng(7)
    for _ in range(50):
        x = state_vector(fdm)
        x[1:3] += rng.uniform(-0.08, 0.08, 2)
        x[6] += rng.uniform(-0.3, 0.3)
        u = np.array([0.6, *rng.uniform(-10.0, 10.0, 3)])
        atm = (1.1, 89000.0, 281.65, 336.4)
        prop = np.array([10.0])
        r = np.array(c.forces_moments(c.K, x, u, atm, prop))
        ref = forces_moments(ac.aero, x, u, atm, prop)
        assert np.max(np.abs(r - ref)) <= 1e-12 * np.max(np.abs(ref))

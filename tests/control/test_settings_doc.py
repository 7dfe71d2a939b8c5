"""MPCSettings says truly which defaults are the paper's and which the project's.

Every field's entry in the docstring ends its say with whose the default is:
"Paper: V" (the paper's value, which the default is and :meth:`MPCSettings.paper`
keeps) or "Project..." (the paper gives none), with "paper: ..." when the project
changed the paper's value.  A field ``paper()`` changes must be one the project
changed; a "Paper: <number>" must be the default.  The check is also fed a docstring
that claims the project's tolerance for the paper.
"""

import re

import numpy as np

from autopilot.control.mpc.settings import MPCSettings


def attribute_entries(doc: str) -> dict[str, tuple[int, int, str]]:
    """Field name -> (its place in its entry, the entry's names, the entry's text),
    from a numpydoc ``Attributes`` section (``hp, hc : int`` is one entry of two)."""
    section = doc.split("Attributes\n    ----------\n", 1)[1]
    entries, current, text = {}, None, {}
    for line in section.splitlines():
        m = re.match(r"    (\w+(?:, \w+)*) : ", line)
        if m:
            current = tuple(m.group(1).split(", "))
            text[current] = ""
        elif current and line.startswith("        "):
            text[current] += " " + line.strip()
    for names, body in text.items():
        for i, name in enumerate(names):
            entries[name] = (i, len(names), body)
    return entries


def _number(text: str, i: int, n: int):
    """The paper's value for the i-th of n names ("Paper: 20, 17."), or None."""
    values = re.match(r"\s*(-?\d+(?:\.\d+)?(?:, -?\d+(?:\.\d+)?)*)(?:\.|\s|$)", text)
    if values is None:
        return None
    numbers = [float(v) for v in values.group(1).split(", ")]
    return numbers[i] if len(numbers) == n else None


def whose_problems(doc: str, default: MPCSettings, paper: MPCSettings) -> list[str]:
    """Where the docstring's "Paper:"/"Project" tags disagree with the settings.

    Parameters
    ----------
    doc : str
        The docstring of ``MPCSettings``.
    default, paper : MPCSettings
        ``MPCSettings()`` and ``MPCSettings.paper()``.

    Returns
    -------
    list of str
        One message per field without a tag, tagged the paper's but changed by
        ``paper()`` or not its number, or changed by ``paper()`` without the paper's
        value named.
    """
    entries = attribute_entries(doc)
    out = []
    for name in MPCSettings.field_names():
        if name not in entries:
            out.append(f"{name}: not documented")
            continue
        i, n, text = entries[name]
        changed = not np.array_equal(np.asarray(getattr(paper, name)),
                                     np.asarray(getattr(default, name)))
        tag = re.search(r"(Paper:|Project\b)(.*)$", text)
        if tag is None:
            out.append(f"{name}: says not whose its default is")
        elif tag.group(1) == "Paper:":
            value = _number(tag.group(2), i, n)
            if changed:
                out.append(f"{name}: the paper's, yet paper() changes it")
            elif value is not None and not np.all(np.asarray(getattr(default, name)) == value):
                out.append(f"{name}: the paper's {value:g} is not the default")
        elif changed and "paper:" not in tag.group(2):
            out.append(f"{name}: paper() changes it, the paper's value is not named")
    return out


def test_each_default_says_truly_whether_it_is_the_papers():
    assert whose_problems(MPCSettings.__doc__, MPCSettings(), MPCSettings.paper()) == []


def test_the_check_catches_the_projects_tolerance_called_the_papers():
    doc = MPCSettings.__doc__
    wrong = re.sub(r"(    tol : float\n(?:        .*\n)*?        .*?)Project: 0\.03[^\n]*",
                   r"\1Paper: 0.03.", doc)
    assert wrong != doc
    assert whose_problems(wrong, MPCSettings(), MPCSettings.paper()) == [
        "tol: the paper's, yet paper() changes it"]
    wrong = doc.replace("Control period dT, s.  Paper: 0.5.", "Control period dT, s.  Paper: 1.")
    assert whose_problems(wrong, MPCSettings(), MPCSettings.paper()) == [
        "dt_s: the paper's 1 is not the default"]
    wrong = doc.replace("Project: 25 (general-aviation", "Project: 25 (general aviation")
    wrong = re.sub(r"heading-mode bank to 22-25 deg\); paper: none\.",
                   "heading-mode bank to 22-25 deg).", wrong)
    assert whose_problems(wrong, MPCSettings(), MPCSettings.paper()) == [
        "bank_limit_deg: paper() changes it, the paper's value is not named"]

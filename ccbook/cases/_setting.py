"""A parsed setting: the value of every parameter of one case, validated once, immutable.

``Case.parse`` turns a raw or partial mapping (``--set`` text, slider values, a Python dict) into a
:class:`Setting`; every entry point of a case parses what it is given, and a :class:`Setting` of the
same case passes through unchanged, so a value is read and checked once, at the boundary. ``params``
stays the word for the declarations (:class:`~ccbook.cases._param.Param`, ``Case.params``).
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from typing import Any

from ccbook.cases._param import Param
from ccbook.errors import InfeasibleDesign, InvalidInput, describe
from ccbook.limits import check_steps

__all__ = ["Setting", "parse_setting", "blame_changed", "blame_infeasible"]

#: the steps a horizon must hold at least one of: the Euler step, the sampling period, the shortest hold
_STEPS = {"dt": "one Euler step", "h": "one sampling period", "h_min": "one hold of h_min"}


class Setting(Mapping):
    """The values of every parameter of one case, as :meth:`ccbook.cases._base.Case.parse` returned them.

    A read-only mapping (name → value; the values are numbers, text, booleans and tuples, so the
    whole setting is immutable). ``dict(setting, u_max=2.0)`` is a raw mapping again, which the
    case's entry points parse.

    Parameters
    ----------
    case : str
        The name of the case that parsed it.
    params : tuple of Param
        The declarations it was parsed against (the case's ``params``): a case takes a setting as
        parsed only when it has these very declarations.
    values : mapping of str → object
        Every parameter's value, already converted and validated.
    """

    __slots__ = ("case", "params", "_values")

    def __init__(self, case: str, params: tuple[Param, ...], values: Mapping[str, Any]):
        object.__setattr__(self, "case", case)
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "_values", dict(values))

    def __setattr__(self, name, value):
        raise AttributeError(f"a Setting is read-only: case.parse(dict(setting, {name}=...)) makes another")

    def __getitem__(self, key: str) -> Any:
        return self._values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        return f"Setting({self.case!r}, {self._values!r})"

    def __reduce__(self):
        return (Setting, (self.case, self.params, self._values))

    def of(self, case) -> bool:
        """Whether this setting was parsed by ``case`` (its name and its very declarations)."""
        return self.params is case.params and self.case == case.name


def parse_setting(case, setting: Mapping[str, Any] | None) -> Setting:
    """``case``'s defaults updated with the validated values of ``setting`` (see ``Case.parse``).

    A :class:`Setting` of ``case`` is returned as it is; one of another case is refused.
    """
    if isinstance(setting, Setting) and setting.of(case):
        return setting
    if setting is None:
        setting = {}
    if not isinstance(setting, Mapping):
        first = case.params[0]
        raise InvalidInput(
            "setting",
            setting,
            "must be a mapping of parameter name to value",
            hint=f"e.g. case.parse({{'{first.name}': {first.default!r}}})",
        )
    if isinstance(setting, Setting) and setting.case != case.name:
        raise InvalidInput(
            "setting", setting.case, f"is a setting of another case: {case.name} needs its own"
        )
    defaults = case.defaults()
    values = dict(defaults)
    for key, raw in setting.items():
        if not isinstance(key, str):
            raise InvalidInput("key", key, "must be text: a parameter name")
        values[key] = case.param(key).convert(raw)
    try:
        case.validate(values)
        if "t_final" in values and "dt" in values:  # bounded before any design or run starts
            _check_horizon(values)
    except InvalidInput as exc:
        raise blame_changed(exc, case, values, defaults) from None
    return Setting(case.name, case.params, values)


def _check_horizon(values: Mapping[str, Any]) -> None:
    """``t_final`` holds at least one step of each of dt, h, h_min, and at most the limits' steps."""
    t_final = values["t_final"]
    for key, what in _STEPS.items():
        if key in values and not t_final >= values[key] * (1.0 - 1e-9):
            raise InvalidInput(
                "t_final",
                t_final,
                f"must be at least {key} = {values[key]:g}: a run holds at least {what}",
            )
    check_steps(t_final, values["dt"])
    if "h" in values:
        check_steps(t_final, values["h"], "h")


def blame_changed(
    exc: InvalidInput, case, values: Mapping[str, Any], defaults: Mapping[str, Any] | None = None
) -> InvalidInput:
    """``exc`` naming the parameters the reader changed, when it names none of them.

    A check of one parameter (``ref_amp`` inside the workspace ``x_max``) or of internal data (the
    data of Lemma 7) can fail because the reader changed another one (``x_max``): the error then
    names the changed parameters (those its message speaks of, if any) and their values, and says
    what failed. ``exc`` itself is returned when it names a changed parameter, or when nothing was
    changed; an error naming several parameters with their values (``x_max/y_max = [0.5, 1.5]``) of
    which the reader changed only some names those (``x_max = 0.5``).

    Parameters
    ----------
    exc : InvalidInput
    case : Case
        Whose parameters ``values`` holds.
    values : mapping
        Every parameter's value (a parsed or a raw full setting).
    defaults : mapping, optional
        The case's defaults (``case.defaults()`` when omitted).

    Returns
    -------
    InvalidInput
    """
    changed = _changed(case, values, defaults)
    named = set(str(exc.argument).split("/"))
    if not changed:
        return exc
    if named & changed.keys():
        return _changed_part(exc, changed)
    mentioned = {k: v for k, v in changed.items() if re.search(rf"(?<!\w){re.escape(k)}(?!\w)", exc.problem)}
    changed = mentioned or changed  # those the failed check speaks of (h_min in "at least h_min = 20")
    problem = exc.problem  # internal data (x_bounds, Lemma 7's gq): the reader knows only what failed
    if named <= {p.name for p in case.params}:
        problem = f"makes {exc.argument} = {describe(exc.value)} fail: {exc.problem}"
    value = next(iter(changed.values())) if len(changed) == 1 else changed
    return InvalidInput("/".join(changed), value, problem, hint=exc.hint)


def _changed_part(exc: InvalidInput, changed: Mapping[str, Any]) -> InvalidInput:
    """``exc`` naming only the changed ones of the parameters it names with their values, in order."""
    keys = str(exc.argument).split("/")
    value = exc.value
    if (
        len(keys) < 2
        or not isinstance(value, list | tuple)
        or len(value) != len(keys)
        or changed.keys() >= set(keys)
    ):
        return exc  # one key, a ratio (t_final/dt) or every named key changed
    kept = [(k, v) for k, v in zip(keys, value) if k in changed]
    shown = kept[0][1] if len(kept) == 1 else dict(kept)
    return InvalidInput("/".join(k for k, _ in kept), shown, exc.problem, hint=exc.hint)


def _changed(case, values: Mapping[str, Any], defaults: Mapping[str, Any] | None) -> dict[str, Any]:
    """The parameters of ``case`` whose value in ``values`` is not the default."""
    defaults = case.defaults() if defaults is None else defaults
    return {p.name: values[p.name] for p in case.params if values[p.name] != defaults[p.name]}


def blame_infeasible(
    exc: InfeasibleDesign, case, values: Mapping[str, Any], defaults: Mapping[str, Any] | None = None
) -> InfeasibleDesign:
    """``exc`` showing the parameters the reader changed instead of a method's internal data.

    A method raises :class:`InfeasibleDesign` with the data it solved (the workspace bounds of
    Theorem 4, the bounds Lemma 7 was given): names the reader never set. When ``exc`` carries such a
    name and the reader changed parameters, the error shows those (with the same reason, hint and
    status); otherwise ``exc`` itself is returned.

    Parameters
    ----------
    exc : InfeasibleDesign
    case : Case
        Whose parameters ``values`` holds.
    values : mapping
        Every parameter's value (a parsed setting).
    defaults : mapping, optional
        The case's defaults (``case.defaults()`` when omitted).

    Returns
    -------
    InfeasibleDesign
    """
    if exc.params.keys() <= {p.name for p in case.params}:
        return exc
    changed = _changed(case, values, defaults)
    if not changed:
        return exc
    return InfeasibleDesign(exc.case, exc.reason, changed, hint=exc.hint, status=exc.status)

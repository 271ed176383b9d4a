"""What a case declares (its parameters, forms, controllers, panel layout) and the checks against it.

:class:`CaseDeclarations` holds the class attributes every case sets and the boundary checks that read
them: :meth:`~CaseDeclarations.parse` (a raw or partial mapping of values into a
:class:`~ccbook.cases._setting.Setting`, :func:`~ccbook.cases._setting.parse_setting`), ``validate``
(checks across parameters, a case's own), ``check_design`` (a design of another case is refused),
``check_form``, ``check_controller``, ``resolve_form``, ``param``, ``defaults`` and ``slider_params``.
The entry points of :class:`ccbook.cases._base.Case` call these before any hook.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ccbook.cases._param import Param
from ccbook.cases._setting import Setting, parse_setting
from ccbook.errors import InvalidInput
from ccbook.lmi._record import Design

__all__ = ["CaseDeclarations"]


class CaseDeclarations:
    """The class attributes of a case and the checks of values and designs against them."""

    name: str = ""
    chapter: int = 0
    title: str = ""
    params: tuple[Param, ...] = ()
    forms: tuple[str, ...] = ("valid",)
    controllers: tuple[str, ...] = ()
    #: the Explore panel's feasibility map or None: ``x``, ``y`` (parameter names), ``x_values``, ``y_values``
    explore_map: Mapping[str, Any] | None = None
    #: size of the Explore panel's figure in inches (at most 8.4 wide: 840 px at 100 dpi)
    explore_figsize: tuple[float, float] = (8.4, 3.6)
    #: toggles (besides the sliders) whose other choices the panel tries when it looks for a hint
    hint_toggles: tuple[str, ...] = ()
    #: parameters that change the simulation but no design: the panel's hints do not try them and its
    #: feasibility map is kept when they move
    design_free: tuple[str, ...] = ()
    #: the ``Design.name`` values this case's designs carry (default: the case name)
    design_names: tuple[str, ...] = ()
    #: the parameter holding the initial state of :meth:`run`
    start: str = "x0"
    #: the case's drawing module (its folder's ``view``: ``explore_figure``, ``explore_render``, ``figures``)
    view: Any = None

    def parse(self, setting: Mapping[str, Any] | None = None) -> Setting:
        """The defaults updated with the validated values of ``setting`` (text or values).

        A :class:`Setting` this case parsed is returned unchanged (nothing is read again); any other
        mapping is read value by value, as ``--set`` values are.

        Parameters
        ----------
        setting : mapping, optional
            Values by name, text or values (:meth:`parse`); the others keep their defaults.

        Returns
        -------
        Setting

        Raises
        ------
        InvalidInput
            ``setting`` is not a mapping or is a setting of another case, a key is unknown, or a value
            is not admissible.
        """
        return parse_setting(self, setting)

    def validate(self, values: Mapping[str, Any]) -> None:
        """Checks that involve several parameters (override when needed).

        Parameters
        ----------
        values : mapping
            Every parameter's value, each admissible on its own.
        """

    def check_design(self, design: Any, required: bool = False) -> Design | None:
        """``design`` if it is a :class:`Design` of this case (None passes unless ``required``).

        Parameters
        ----------
        design : Design or None
        required : bool

        Returns
        -------
        Design or None
        """
        if design is None and not required:
            return None
        names = self.design_names or (self.name,)
        if not isinstance(design, Design):
            raise InvalidInput("design", design, f"must be a Design of case {self.name}")
        if design.name not in names:
            raise InvalidInput(
                "design",
                design.name,
                f"is a design of {design.name!r}; case {self.name} needs one of its own ({', '.join(names)})",
                hint=f"make it with get_case({self.name!r}).design(setting)",
            )
        return design

    def param(self, key: str) -> Param:
        """The parameter called ``key``; ``InvalidInput`` listing the keys otherwise.

        Parameters
        ----------
        key : str

        Returns
        -------
        Param
        """
        for p in self.params:
            if p.name == key:
                return p
        raise InvalidInput(
            "key",
            key,
            f"is not a parameter of case {self.name}",
            hint="keys: " + ", ".join(p.name for p in self.params),
        )

    def defaults(self) -> dict[str, Any]:
        """Every parameter at its default.

        Returns
        -------
        dict
        """
        return {p.name: p.default for p in self.params}

    def check_form(self, form: str | None) -> str:
        """The form to use: the first of ``forms`` by default; ``InvalidInput`` if unknown.

        Parameters
        ----------
        form : str or None

        Returns
        -------
        str
        """
        if form is None:
            return self.forms[0]
        if form not in self.forms:
            raise InvalidInput("form", form, f"case {self.name} has forms: " + ", ".join(self.forms))
        return form

    def check_controller(self, controller: str | None) -> str:
        """The controller name to use (the first by default).

        Parameters
        ----------
        controller : str or None

        Returns
        -------
        str
        """
        if controller is None:
            return self.controllers[0]
        if controller not in self.controllers:
            raise InvalidInput(
                "controller", controller, f"case {self.name} has controllers: " + ", ".join(self.controllers)
            )
        return controller

    def resolve_form(self, setting: Mapping[str, Any], form: str | None = None) -> str:
        """An explicit ``form`` wins, then the ``form`` parameter (the Explore toggle), then the first.

        Parameters
        ----------
        setting : mapping
        form : str, optional

        Returns
        -------
        str
        """
        return self.check_form(form if form is not None else setting.get("form"))

    def slider_params(self) -> Sequence[Param]:
        """The parameters that get a slider (or a toggle for choices).

        Returns
        -------
        list of Param
        """
        return [p for p in self.params if p.slider is not None or p.toggle]

"""The command line's commands on one case: ``cases``, ``design`` and ``simulate``.

``cases`` lists the case names and their parameters, ``design`` solves a case's design and re-checks it
(exit status 4 when it is not certified), ``simulate`` runs a case in closed loop. Each handler takes the
parsed arguments and returns the exit status; errors are ccbook errors, turned into exit statuses by
:func:`ccbook.cli._main.main`.
"""

from __future__ import annotations

from ccbook.cases import CASES, case_names, get_case
from ccbook.cli._io import EXIT_NOT_CERTIFIED, EXIT_OK, emit, overrides
from ccbook.errors import InvalidInput

__all__ = ["COMMANDS"]


def _cmd_cases(args) -> int:
    if args.json:
        listing = {
            name: {
                "chapter": CASES[name].chapter,
                "title": CASES[name].title,
                "forms": list(CASES[name].forms),
                "controllers": list(CASES[name].controllers),
                "params": {p.name: p.to_dict() for p in CASES[name].params},
            }
            for name in case_names()
        }
        emit(listing)
        return EXIT_OK
    for name in case_names():
        cls = CASES[name]
        print(f"{name}  (chapter {cls.chapter}): {cls.title}")
        print(f"  forms: {', '.join(cls.forms)}; controllers: {', '.join(cls.controllers)}")
        for p in cls.params:
            print(f"    {p.name} = {p.default!s:<14} {p.doc}")
    return EXIT_OK


def _cmd_design(args) -> int:
    from ccbook.lmi._solvers import check_design_solver

    case = get_case(args.case)
    solver = check_design_solver(args.solver)
    given = overrides(args.set)
    params = case.parse(given)
    if args.form is not None and "form" in given and case.check_form(args.form) != params["form"]:
        raise InvalidInput("--form", args.form, f"contradicts --set form={params['form']}")
    form = case.check_form(args.form or params.get("form"))
    if "form" in params:
        params = case.parse(dict(params, form=form))
    design = case.design(params, form=form, solver=solver)
    record = {"case": case.name, "params": params, **design.to_dict(), "form": form}
    status = EXIT_OK if design.certified else EXIT_NOT_CERTIFIED
    if args.json:
        emit(record)
        return status
    failed = design.failures()
    verdict = "CERTIFIED" if design.certified else "NOT CERTIFIED (fails: " + ", ".join(failed) + ")"
    print(f"{case.name}: form {form}, solver {design.solver}, {record['solve_ms']:.1f} ms: {verdict}")
    for key, mat in design.matrices.items():
        print(f"  {key} = {mat.round(6).tolist()}")
    print("  hypotheses:")
    for row in design.hypotheses():
        value = "—" if row["value"] is None else f"{row['value']:.6g}"
        print(f"    {'ok   ' if row['passed'] else 'FAILS'} {row['name']}: {value} ({row['meaning']})")
    return status


def _cmd_simulate(args) -> int:
    case = get_case(args.case)
    given = overrides(args.set)
    params = case.parse(given)
    chosen = args.controller
    if "controller" in given:  # a case whose panel toggles the controller has it as a parameter
        if chosen is not None and chosen != params["controller"]:
            raise InvalidInput(
                "--controller",
                chosen,
                f"contradicts --set controller={params['controller']}",
                hint="give one",
            )
        chosen = params["controller"]
    controller = case.check_controller(chosen)
    if "controller" in params:
        params = case.parse(dict(params, controller=controller))
    traj, metrics = case.simulate(params, controller)
    record = {
        "case": case.name,
        "controller": controller,
        "params": params,
        "t_final": float(traj.t[-1]),
        "dt": traj.dt,
        "metrics": metrics,
    }
    if args.json:
        emit(record)
    else:
        print(f"{case.name} with {controller}: {traj.t[-1]:.3g} s at dt = {traj.dt:g}")
        for key, value in metrics.items():
            print(f"  {key}: {value}")
    return EXIT_OK


def _add_cases(sub) -> None:
    p = sub.add_parser("cases", help="the case names and their parameters")
    p.add_argument("--json", action="store_true")


def _add_case_command(sub, name: str, helptext: str):
    p = sub.add_parser(name, help=helptext)
    p.add_argument("case")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--json", action="store_true")
    return p


def _add_design(sub) -> None:
    p = _add_case_command(sub, "design", "solve a case's design and re-check it")
    p.add_argument("--form", default=None)
    p.add_argument("--solver", default="CLARABEL")


def _add_simulate(sub) -> None:
    p = _add_case_command(sub, "simulate", "simulate a case in closed loop")
    p.add_argument("--controller", default=None)


#: command name → (add its sub-parser, its handler)
COMMANDS = {
    "cases": (_add_cases, _cmd_cases),
    "design": (_add_design, _cmd_design),
    "simulate": (_add_simulate, _cmd_simulate),
}

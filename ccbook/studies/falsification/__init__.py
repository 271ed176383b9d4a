"""The falsification harness: adversarial, vectorised simulations of a case's certified design.

``falsify(case, runs=..., seed=..., setting=...)`` (also ``python -m ccbook falsify CASE``) starts runs
on the boundary of the certified set, at x(0), at extreme points of the set ∩ the constraints and
(aimed, :func:`~ccbook.studies.falsification._scenarios.aim`) at the boundary points, instants and
disturbance corners where the applied law drives the level outwards fastest, drives them with
disturbances at their bound (constant ±, bang-bang, greedy worst case, sinusoids) and uncertain
parameters at their extremes, steps them all together as arrays (runs, n) with the
case's engine (explicit Euler at its dt) and a share of them with an RK4 reference at dt/10 (and, for
a sampled law, a few with ``solve_ivp`` and the input held between the law's instants, :mod:`.held`),
examines every excess before calling it a violation (dt/2 … dt/16 and, for the discontinuous ISM law,
the ideal sliding motion by ``solve_ivp``: :mod:`.refine`, :mod:`.sliding`), and counts the violations
by kind (:mod:`ccbook.studies.falsification._harness` states each tolerance), a case's further
checks among them (``ip-example``: the enclosure x̲ ≤ x ≤ x̄ of its interval predictor,
:mod:`ccbook.cases.ip_example._batch`). A case takes part by implementing
``Case.falsify_model(setting, design)``, which returns a :class:`ccbook.loops._model.BatchModel` (see the
:class:`ccbook.cases._base.Case` docstring).

This layer sits between ``cases`` and ``cli``/``bench``: it imports the cases, never the reverse.
The function is public as ``ccbook.falsify``; the package has another name, so that the two never clash.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)

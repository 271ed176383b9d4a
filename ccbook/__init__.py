"""ccbook: an interactive workbook on robust control of systems with input and state constraints.

It follows the thesis *New Robust Control Strategies for Dynamical Systems with Input Saturation and
State Constraints* (A. Gutiérrez Ortega), chapter by chapter.

Architecture
------------
Subpackages are layers; each imports only the layers below it (``lint-imports`` checks this):

============  ======================================================================================
``cli``       the command line, ``python -m ccbook``: ``main``, one module per command group, ``io`` (top)
``teaching``  exercise checkers, the appendix's comparison helpers, the nbgrader course, HTML export
``studies``   falsification, sweeps (grids of designs), every figure with its caption, the benchmark
``cases``     one folder per thesis example: ``case`` (parameters, design, runs), ``view``, ``batch``
``views``     drawing primitives (matplotlib) and the Explore panel (ipywidgets)
``methods``   one folder per thesis chapter: ``saturation`` (ch. 2), ``ism`` (ch. 3), ``interval``
              (ch. 4), ``sampled`` (ch. 5); each holds its LMIs, its design objects and its own law
``thesis``    what the thesis printed: numbers and printed forms of the LMIs, one module per chapter
``sim``       the simulation engine, the plants, generic controllers and disturbances
``lmi``       the LMI machinery (cvxpy), the shared set conditions and the ``Design`` record
``core``      sets, interval arithmetic, LPV descriptions, compiled affine maps (numpy and scipy only)
============  ======================================================================================

``validation``, ``limits`` and ``errors`` sit under everything. The data flow is
model (``sim.plants``) → design (``methods``, solved with ``lmi``) → certificate (``Design.checks``)
→ simulation (``sim.engine``) → picture (``views``) → panel (``views.panel`` via ``cases``).

Public imports
--------------
Everything a notebook needs is importable from the top, lazily (``import ccbook`` loads nothing
heavy; ``from ccbook import Ellipsoid`` loads only ``ccbook.core.sets``)::

    from ccbook import Ellipsoid, Polytope, get_case, explore_case, simulate

``ccbook.__all__`` lists these names (grouped in the README, "Public imports"); the printed numbers
are also ``from ccbook.thesis import ch3`` (``ch4``, ``ch5``). Deeper module paths are the package's own
business and may move. The README's "Architecture" section is the long form of this docstring.
"""

from importlib import import_module

__version__ = "0.1.0"

_PUBLIC = {
    "ccbook.errors": ("CcbookError", "InvalidInput", "InfeasibleDesign"),
    "ccbook.core.sets": ("Ellipsoid", "Polytope"),
    "ccbook.core.intervals": ("pos", "neg", "product_bounds", "interval_product_bounds", "require_metzler"),
    "ccbook.core.lpv": ("polytopic_model",),
    "ccbook.lmi.program": ("Lmi", "LmiProgram", "recheck"),
    "ccbook.lmi.blocks": ("block", "diag", "he"),
    "ccbook.lmi.record": ("Design", "Check", "Margin"),
    "ccbook.lmi.inscribed": ("inscribed_ellipsoid",),
    "ccbook.sim.engine": ("metrics", "Trajectory"),
    "ccbook.loops": ("simulate",),
    "ccbook.sim.controllers": ("Linear", "SaturatedLinear", "SampleAndHold", "saturation", "dead_zone"),
    "ccbook.sim.disturbances": ("Zero", "Constant", "Sinusoid", "RandomPiecewise", "WorstCase"),
    "ccbook.sim.unicycle": ("Unicycle", "Lemniscate", "Sine", "tracking_errors", "error_rates"),
    "ccbook.sim.unicycle_lpv": ("umr_lpv", "f_max"),
    "ccbook.sim.plants.omr": ("OmrModel", "OmrPlant"),
    "ccbook.sim.plants.omr_signals": ("OmrPerturbation", "TanhSteps"),
    "ccbook.sim.decoupled": ("Decoupled",),
    "ccbook.sim.plants": ("LinearPlant", "Pendulum", "IpExamplePlant", "EtExamplePlant", "et_example_lpv"),
    "ccbook.thesis.lemma6": ("corrected_printed_lmis",),
    "ccbook.thesis.ch5": ("lemma7_reading_eig", "printed_79_margin"),
    "ccbook.methods.saturation": ("SaturationDesign",),
    "ccbook.methods.ism.law": ("IsmGain", "IsmController", "extended_system", "projector", "sliding_matrix"),
    "ccbook.methods.ism.theorem1": ("IsmDesign",),
    "ccbook.methods.ism.lemma11": ("a_max", "error_polytope", "Lemma11Design"),
    "ccbook.methods.ism.unit_vector": ("UnitVectorGain", "TrackingIsm"),
    "ccbook.methods.ism.theorem4": ("Theorem4Design",),
    "ccbook.methods.interval.feedback": ("IntervalFeedbackDesign",),
    "ccbook.methods.interval.certified": ("CertifiedIntervalDesign",),
    "ccbook.methods.interval.mpc": ("IntervalMPC",),
    "ccbook.methods.interval.controller": ("feedback_law",),
    "ccbook.methods.sampled.lemma7": ("Lemma7Design",),
    "ccbook.methods.sampled.lemma8": ("Lemma8Check",),
    "ccbook.methods.sampled.lemma9": ("Lemma9Design",),
    "ccbook.methods.sampled.algorithm52": ("largest_feasible",),
    "ccbook.methods.sampled.theorem3": ("Theorem3Problem",),
    "ccbook.methods.sampled.trigger": ("Rule73", "excursion_radius", "thesis_epsilon", "threshold_level"),
    "ccbook.methods.sampled.zoh": ("c2d_check", "sampled_check"),
    "ccbook.thesis.ch8": ("CH8",),
    "ccbook.views.animation": ("robot_animation",),
    "ccbook.cases.umr_et.runs": ("tracking_table",),
    "ccbook.views.intervals": ("plot_tube", "shade_mpc", "tube"),
    "ccbook.views.tables": ("markdown_table",),
    "ccbook.teaching.appendix": ("fmt", "heading_link", "max_gap", "comparison_rows", "missing_anchors"),
    "ccbook.views.sweep": ("plot_feasibility_map",),
    "ccbook.cases": ("CASES", "Case", "Param", "case_names", "get_case", "explore_case"),
    "ccbook.studies.falsification": ("falsify",),
    "ccbook.studies.sweeps": ("sweep", "SweepResult"),
    "ccbook.studies.feasibility": ("certified_at", "design_at", "feasibility_grid", "largest", "smallest"),
    "ccbook.cases.custom": ("from_matrices",),
    "ccbook.loops.model": ("BatchModel",),
}
_WHERE = {name: module for module, names in _PUBLIC.items() for name in names}
_WHERE["plotting"] = "ccbook.views.plotting"

__all__ = sorted(_WHERE)


def __getattr__(name):
    """Import a public name on first use (PEP 562), so ``import ccbook`` stays light."""
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'ccbook' has no attribute {name!r}")
    if name == "plotting":
        return import_module(module)
    return getattr(import_module(module), name)


def __dir__():
    return __all__

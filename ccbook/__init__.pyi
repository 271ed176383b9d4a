"""Public names of ccbook, read by type checkers and by ``lazy_loader.attach_stub`` at run time."""

from .cases import CASES, Case, Param, case_names, explore_case, get_case
from .cases.custom import from_matrices
from .cases.umr_et._runs import tracking_table
from .core._intervals import interval_product_bounds, neg, pos, product_bounds, require_metzler
from .core._lpv import polytopic_model
from .core.sets import Ellipsoid, Polytope
from .errors import CcbookError, InfeasibleDesign, InvalidInput
from .lmi._blocks import block, diag, he
from .lmi._inscribed import inscribed_ellipsoid
from .lmi._program import Lmi, LmiProgram, recheck
from .lmi._record import Check, Design, Margin
from .loops import simulate
from .loops._model import BatchModel
from .methods._saturation import SaturationDesign, SaturationProblem
from .methods.interval._certified import CertifiedIntervalDesign, CertifiedIntervalProblem
from .methods.interval._controller import feedback_law
from .methods.interval._feedback import IntervalFeedbackDesign, IntervalFeedbackProblem
from .methods.interval._mpc import IntervalMPC
from .methods.ism._law import IsmController, IsmGain, extended_system, projector, sliding_matrix
from .methods.ism._lemma11 import Lemma11Design, Lemma11Problem, a_max, error_polytope
from .methods.ism._theorem1 import IsmDesign, Theorem1Problem
from .methods.ism._theorem4 import Theorem4Design, Theorem4Problem
from .methods.ism._unit_vector import TrackingIsm, UnitVectorGain
from .methods.sampled._algorithm52 import largest_feasible
from .methods.sampled._lemma7 import Lemma7Design, Lemma7Problem
from .methods.sampled._lemma8 import Lemma8Check
from .methods.sampled._lemma9 import Lemma9Design, Lemma9Problem
from .methods.sampled._theorem3 import Theorem3Problem
from .methods.sampled._trigger import Rule73, excursion_radius, thesis_epsilon, threshold_level
from .methods.sampled._zoh import c2d_check, sampled_check
from .sim._controllers import Linear, SampleAndHold, SaturatedLinear, dead_zone, saturation
from .sim._decoupled import Decoupled
from .sim._disturbances import Constant, RandomPiecewise, Sinusoid, WorstCase, Zero
from .sim._engine import Trajectory, metrics
from .sim._unicycle import Lemniscate, Sine, Unicycle, error_rates, tracking_errors
from .sim._unicycle_lpv import f_max, umr_lpv
from .sim.plants import EtExamplePlant, IpExamplePlant, LinearPlant, Pendulum, et_example_lpv
from .sim.plants._omr import OmrModel, OmrPlant
from .sim.plants._omr_signals import OmrPerturbation, TanhSteps
from .studies._feasibility import certified_at, design_at, feasibility_grid, largest, smallest
from .studies._sweeps import SweepResult, sweep
from .studies.falsification import falsify
from .teaching._appendix import comparison_rows, fmt, heading_link, max_gap, missing_anchors
from .thesis._lemma6 import corrected_printed_lmis
from .thesis.ch5 import lemma7_reading_eig, printed_79_margin
from .thesis.ch8 import CH8
from .views import plotting
from .views._animation import robot_animation
from .views._intervals import plot_tube, shade_mpc, tube
from .views._sweep import plot_feasibility_map
from .views._tables import markdown_table

__version__: str

__all__ = [
    "BatchModel",
    "CASES",
    "CH8",
    "Case",
    "CcbookError",
    "CertifiedIntervalDesign",
    "CertifiedIntervalProblem",
    "Check",
    "Constant",
    "Decoupled",
    "Design",
    "Ellipsoid",
    "EtExamplePlant",
    "InfeasibleDesign",
    "IntervalFeedbackDesign",
    "IntervalFeedbackProblem",
    "IntervalMPC",
    "InvalidInput",
    "IpExamplePlant",
    "IsmController",
    "IsmDesign",
    "IsmGain",
    "Lemma11Design",
    "Lemma11Problem",
    "Lemma7Design",
    "Lemma7Problem",
    "Lemma8Check",
    "Lemma9Design",
    "Lemma9Problem",
    "Lemniscate",
    "Linear",
    "LinearPlant",
    "Lmi",
    "LmiProgram",
    "Margin",
    "OmrModel",
    "OmrPerturbation",
    "OmrPlant",
    "Param",
    "Pendulum",
    "Polytope",
    "RandomPiecewise",
    "Rule73",
    "SampleAndHold",
    "SaturatedLinear",
    "SaturationDesign",
    "SaturationProblem",
    "Sine",
    "Sinusoid",
    "SweepResult",
    "TanhSteps",
    "Theorem1Problem",
    "Theorem3Problem",
    "Theorem4Design",
    "Theorem4Problem",
    "TrackingIsm",
    "Trajectory",
    "Unicycle",
    "UnitVectorGain",
    "WorstCase",
    "Zero",
    "a_max",
    "block",
    "c2d_check",
    "case_names",
    "certified_at",
    "comparison_rows",
    "corrected_printed_lmis",
    "dead_zone",
    "design_at",
    "diag",
    "error_polytope",
    "error_rates",
    "et_example_lpv",
    "excursion_radius",
    "explore_case",
    "extended_system",
    "f_max",
    "falsify",
    "feasibility_grid",
    "feedback_law",
    "fmt",
    "from_matrices",
    "get_case",
    "he",
    "heading_link",
    "inscribed_ellipsoid",
    "interval_product_bounds",
    "largest",
    "largest_feasible",
    "lemma7_reading_eig",
    "markdown_table",
    "max_gap",
    "metrics",
    "missing_anchors",
    "neg",
    "plot_feasibility_map",
    "plot_tube",
    "plotting",
    "polytopic_model",
    "pos",
    "printed_79_margin",
    "product_bounds",
    "projector",
    "recheck",
    "require_metzler",
    "robot_animation",
    "sampled_check",
    "saturation",
    "shade_mpc",
    "simulate",
    "sliding_matrix",
    "smallest",
    "sweep",
    "thesis_epsilon",
    "threshold_level",
    "tracking_errors",
    "tracking_table",
    "tube",
    "umr_lpv",
]

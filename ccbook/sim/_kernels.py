"""The compiled-step protocol: each plant, law and disturbance written once, as numba functions.

A model's numbers live in a ``typing.NamedTuple`` with named fields (``law.u0max``, ``plant.J``), and
its class names the one function that steps it:

- a **plant** class has ``rhs(plant, t, x, u, w, dx)``: writes f(t, x, u, w) into ``dx``;
- a **law** class has ``reset(law, state)`` (the state a run starts from) and
  ``step(law, state, t, x, u, sig) -> bool``: writes the input into ``u`` and its named signals into
  ``sig``, updates ``state`` and returns whether a new value was sent at this call; a law whose state
  restarts part of the plant's (chapter 4's predictor) also has ``jump(law, state, t, x) -> bool``;
- a **disturbance** class has ``value(dist, t, x, w)``: writes w(t, x) into ``w``;
- a **trigger** class (the event rule of an event-triggered law) has ``fires(trig, t, x, held) -> bool``:
  whether a new value is asked for at (t, x) while ``held`` is on the channel.

The arrays are float64 and one-dimensional. :func:`rhs`, :func:`reset`, :func:`step`, :func:`jump`,
:func:`value` and :func:`fires` call the function the class names, in compiled code (resolved when a
loop is compiled, from the NamedTuple's type: nothing is looked up at run time) and in plain Python
alike, so a law made of other laws (a hold around a law, one law per block of the state, an
event-triggered law around a law and a trigger) calls its parts the same way.
:func:`kernel` is the one decorator of those functions (``numba.njit`` with the cache on disk); with
``NUMBA_DISABLE_JIT=1`` it returns them as written and the whole workbook runs as plain Python.

The Python objects of :mod:`ccbook.sim` and :mod:`ccbook.methods` (the engine's plants, laws and
disturbances) carry their NamedTuple as ``kernel`` and call these same functions, uncompiled
(:func:`python`), when the engine steps them one call at a time; :mod:`ccbook.loops` runs the compiled
loop. :func:`kernel_stamp` fingerprints the source of every module that defines kernels: the compiled
loops are cached under it, so editing a model recompiles what uses it, and nothing else is needed.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import inspect
import warnings
from pathlib import Path
from typing import NamedTuple

import numba
import numpy as np
from numba.core.errors import NumbaIRAssumptionWarning
from numba.extending import overload

__all__ = [
    "kernel",
    "python",
    "rhs",
    "reset",
    "step",
    "jump",
    "value",
    "fires",
    "kernel_stamp",
    "quiet_compile",
    "twin",
    "MARKER",
    "KernelPlant",
    "KernelLaw",
    "KernelDisturbance",
    "KernelTrigger",
    "PythonLaw",
    "PythonTrigger",
    "PythonPlant",
    "part",
    "trigger_part",
    "compiled",
]

#: The text by which :func:`kernel_stamp` recognises a module that defines kernels.
MARKER = "@kernel"
_PACKAGE = Path(__file__).resolve().parents[1]


def kernel(function=None, *, inline: bool = False):
    """Compile ``function`` with numba (no Python objects, cached on disk); Python calls its body.

    ``@kernel(inline=True)`` is for the small helpers that the step functions call at every step
    (``loops._monitors.block_level``): numba compiles the body into each compiled caller. A compiled
    function that calls another keeps a reference count of each array it takes (two atomic operations
    per array and call, because the call may raise); one that calls nothing keeps none, so its callers
    pay nothing for the arrays they pass.
    """
    if function is None:
        return functools.partial(kernel, inline=inline)
    return numba.njit(cache=True, inline="always" if inline else "never")(function)


@contextlib.contextmanager
def quiet_compile():
    """Compile inside this block without numba's pedantic SSA notes on inlined kernels.

    A helper inlined at numba's IR level (the interval predictor's row sums, where a call per row
    would cost more than the row) makes numba note ``NumbaIRAssumptionWarning`` for the loop variables
    it renames, an internal check, not a fault of the code. The filter lives only inside the block.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NumbaIRAssumptionWarning)
        yield


def twin(function=None, *, inline: bool = False):
    """``function`` as written, callable from plain Python and from compiled code alike.

    For helpers of the compiled loops that call the dispatching functions of this module: numba
    compiles ``function`` itself wherever compiled code calls it (an overload whose implementation is
    ``function``, compiled once per signature), and Python calls it as it is, so one body serves both.

    ``inline=True`` (``@twin(inline=True)``) is for the body of a loop, called once per run: numba then
    inlines it where it is called, before typing (its untyped inliner reads the ``targetoptions`` and
    ``py_func`` a jitted function has), so it is no compiled unit of its own: its code is optimised and
    emitted once, in its caller, not again inside it, and the kernels it calls are typed in the
    caller's context, shared with the caller's other calls. A helper called at every step stays a unit:
    inlined, each call would count references to its array arguments (measured: ``falsify`` of 1 000
    pendulum runs took 1.7 times as long with the step helpers inlined).
    """
    if function is None:
        return functools.partial(twin, inline=inline)

    def typer(*args):
        return function

    typer.__signature__ = inspect.signature(function)
    overload(function)(typer)
    if inline:
        function.py_func = function
        function.targetoptions = {"inline": "always"}
    return function


def python(function):
    """The plain-Python function behind a :func:`kernel` (itself when numba's JIT is disabled)."""
    return getattr(function, "py_func", function)


def rhs(plant, t, x, u, w, dx):
    """ẋ = f(t, x, u, w) of ``plant`` into ``dx`` (its class's ``rhs``)."""
    type(plant).rhs(plant, t, x, u, w, dx)


def reset(law, state):
    """The state of ``law`` at the start of a run, into ``state`` (its class's ``reset``)."""
    type(law).reset(law, state)


def step(law, state, t, x, u, sig):
    """One call of ``law`` at (t, x): u and the signals written, whether a value was sent returned."""
    return type(law).step(law, state, t, x, u, sig)


def jump(law, state, t, x):
    """Let ``law`` restart part of the plant's state ``x`` at t (its class's ``jump``, if any)."""
    own = getattr(type(law), "jump", None)
    return False if own is None else own(law, state, t, x)


def value(dist, t, x, w):
    """w(t, x) of ``dist`` into ``w`` (its class's ``value``)."""
    type(dist).value(dist, t, x, w)


def fires(trig, t, x, held):
    """Whether ``trig`` asks for a new value at (t, x) while ``held`` is sent (its class's ``fires``)."""
    return type(trig).fires(trig, t, x, held)


def _named(role: str, holder, attribute: str, names: tuple[str, ...]):
    """The Python body of the function ``attribute`` that the class of ``holder`` (a numba type) names.

    Its arguments must be called ``names`` (the protocol's): numba compiles the body in place of the
    protocol's call and matches the two by name.
    """
    cls = getattr(holder, "instance_class", None)
    fn = getattr(cls, attribute, None) if cls is not None else None
    if fn is None:
        raise numba.core.errors.TypingError(f"{holder} is not a {role}: its class has no {attribute!r}")
    body = python(fn)
    found = tuple(inspect.signature(body).parameters)
    if found != names:
        raise numba.core.errors.TypingError(
            f"the {role} kernel {body.__qualname__} takes {found}; the protocol's {attribute} takes {names}"
        )
    return body


def _no_jump(law, state, t, x):
    return False


def dispatch(stub, role: str, attribute: str, default=None):
    """Let compiled code call ``stub`` as Python does: the function the argument's class names.

    numba compiles that function's own body in place of the call (resolved from the first argument's
    NamedTuple type when the caller is compiled), so a kernel is one function in both worlds. Its
    arguments must carry the names of ``stub``'s (the protocol's): numba checks that they do.
    ``default`` is the body to use when the class names none (``jump``: nothing restarts).
    """
    names = tuple(inspect.signature(stub).parameters)

    def typer(*args):
        cls = getattr(args[0], "instance_class", None)
        if default is not None and getattr(cls, attribute, None) is None:
            return default
        return _named(role, args[0], attribute, names)

    typer.__signature__ = inspect.signature(stub)
    overload(stub)(typer)
    return stub


for _stub, _role, _attribute, _default in (
    (rhs, "plant", "rhs", None),
    (reset, "law", "reset", None),
    (step, "law", "step", None),
    (jump, "law", "jump", _no_jump),
    (value, "disturbance", "value", None),
    (fires, "trigger", "fires", None),
):
    dispatch(_stub, _role, _attribute, _default)


@functools.cache
def kernel_stamp() -> str:
    """SHA-256 of the source of every ccbook module that defines kernels (the marker :data:`MARKER`).

    Computed once per process; the compiled loops of :mod:`ccbook.loops` key numba's cache on it.
    """
    digest = hashlib.sha256()
    for path in sorted(_PACKAGE.rglob("*.py")):
        text = path.read_bytes()
        if MARKER.encode() in text:
            digest.update(str(path.relative_to(_PACKAGE)).encode())
            digest.update(text)
    return digest.hexdigest()


class KernelPlant:
    """An engine plant computed by its kernel: ``plant(t, x, u, w) -> dx`` on tuples of floats.

    Subclasses set ``kernel`` and the sizes ``n``, ``p``, ``q`` in ``__init__``.
    """

    kernel: tuple
    n: int
    p: int
    q: int

    def __call__(self, t: float, x: tuple, u: tuple, w: tuple) -> tuple:
        """The right-hand side f(t, x, u, w) of the plant, by the kernel's ``rhs`` in plain Python."""
        dx = np.empty(self.n)
        python(type(self.kernel).rhs)(self.kernel, float(t), _floats(x), _floats(u), _floats(w), dx)
        return tuple(dx.tolist())


class KernelLaw:
    """An engine controller computed by its kernel (the controller protocol of :mod:`ccbook.sim`).

    Subclasses set ``kernel``, the input size ``p``, the state size ``state_size`` and the names of the
    signals the kernel writes, ``signal_names``, in ``__init__``, then call :meth:`reset`. ``updated`` tells
    whether the last call sent a new value; ``signals`` maps each name to its last value. A law built
    around a law of the reader's own (a plain controller, wrapped by :func:`part`) sets ``compiled``
    false: it runs in plain Python only.
    """

    kernel: tuple
    p: int
    state_size: int = 0
    signal_names: tuple[str, ...] = ()
    compiled: bool = True

    def reset(self) -> None:
        """Forget everything held: the state of a new run."""
        self.state = np.zeros(self.state_size)
        python(type(self.kernel).reset)(self.kernel, self.state)
        self.updated = False
        self.signals = dict.fromkeys(self.signal_names, 0.0)

    def __call__(self, t: float, x: tuple) -> tuple:
        """The input u(t) for the state x, by the kernel's ``step`` in plain Python."""
        u, sig = np.empty(self.p), np.empty(len(self.signal_names))
        sent = python(type(self.kernel).step)(self.kernel, self.state, float(t), _floats(x), u, sig)
        self.updated = bool(sent)
        self.signals = dict(zip(self.signal_names, sig.tolist()))
        return tuple(u.tolist())


def _python_reset(law, state):
    law.law.reset()


def _python_step(law, state, t, x, u, sig):
    out = law.law(t, tuple(x.tolist()))
    for i in range(u.shape[0]):
        u[i] = out[i]
    return bool(getattr(law.law, "updated", True))


class PythonLaw(NamedTuple):
    """A controller of the reader's own inside a law made of laws: called as it is, in plain Python."""

    law: object
    reset = _python_reset
    step = _python_step


def _python_rhs(plant, t, x, u, w, dx):
    out = plant.f(t, tuple(x.tolist()), tuple(u.tolist()), tuple(w.tolist()))
    for i in range(dx.shape[0]):
        dx[i] = out[i]


class PythonPlant(NamedTuple):
    """A plant of the reader's own, ``f(t, x, u, w) -> dx`` on tuples, called as it is, in plain Python."""

    f: object
    rhs = _python_rhs


def part(law) -> tuple:
    """The kernel of ``law`` to build a law of laws with: its own, or a :class:`PythonLaw` around it."""
    return law.kernel if isinstance(law, KernelLaw) else PythonLaw(law)


class KernelTrigger:
    """An event rule computed by its kernel: ``trigger(t, x, held) -> bool`` on tuples of floats.

    Subclasses set ``kernel`` (a NamedTuple whose class names ``fires``) in ``__init__``.
    """

    kernel: tuple

    def __call__(self, t: float, x: tuple, held: tuple) -> bool:
        """Whether the rule asks for a new value at (t, x) while ``held`` is sent, in plain Python."""
        return bool(python(type(self.kernel).fires)(self.kernel, float(t), _floats(x), _floats(held)))


def _python_fires(trig, t, x, held):
    return bool(trig.rule(t, tuple(x.tolist()), tuple(held.tolist())))


class PythonTrigger(NamedTuple):
    """A trigger of the reader's own, ``rule(t, x, held) -> bool`` on tuples, called as it is."""

    rule: object
    fires = _python_fires


def trigger_part(trig) -> tuple:
    """The kernel of the trigger ``trig``: its own, or a :class:`PythonTrigger` around a callable."""
    return trig.kernel if isinstance(trig, KernelTrigger) else PythonTrigger(trig)


def compiled(law) -> bool:
    """Whether ``law`` runs compiled: a :class:`KernelLaw` none of whose parts runs in plain Python.

    (A part of the reader's own: a :class:`PythonLaw` or a :class:`PythonTrigger`.)
    """
    return isinstance(law, KernelLaw) and law.compiled


class KernelDisturbance:
    """An engine disturbance computed by its kernel: ``w(t, x) -> tuple``.

    Subclasses set ``kernel`` and the size ``q`` in ``__init__``.
    """

    kernel: tuple
    q: int

    def __call__(self, t: float, x: tuple) -> tuple:
        """The disturbance w(t) at the state x, by the kernel's ``value`` in plain Python."""
        w = np.empty(self.q)
        python(type(self.kernel).value)(self.kernel, float(t), _floats(x), w)
        return tuple(w.tolist())


def _floats(values) -> np.ndarray:
    return np.asarray(values, dtype=np.float64)

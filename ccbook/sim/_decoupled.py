"""A law made of independent laws acting on consecutive blocks of the state, written once as a kernel.

Chapter 6 designs one chapter-3 controller per subsystem (93) of the OMR and applies them side by
side: each sees its own block z_j = (q_j, q̇_j, x_rj) and sends its own input τ_j. :class:`Decoupled`
is a law of laws (:mod:`ccbook.sim._kernels`): its kernel holds the parts' kernels in a tuple and calls
each on its slices of the state, the law's state, the input and the signals. Compiled, the parts
must be of one kernel type (a tuple numba indexes, e.g. three :class:`~ccbook.methods.ism._law.IsmLaw`);
otherwise the law runs in plain Python.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import accumulate
from typing import NamedTuple

import numba

from ccbook.errors import InvalidInput
from ccbook.sim._kernels import KernelLaw, compiled, kernel, part, reset, step

__all__ = ["Decoupled", "DecoupledLaw"]


@kernel
def decoupled_reset(law, state):
    """Each part's state, on its slice of ``state``."""
    cut = law.states
    for i in range(len(law.parts)):
        reset(law.parts[i], state[cut[i] : cut[i + 1]])


@kernel
def decoupled_step(law, state, t, x, u, sig):
    """U = (u_1(z_1), …, u_m(z_m)), the parts' signals side by side; sent when any part sent."""
    cut, blocks, inputs, signals = law.states, law.blocks, law.inputs, law.signals
    sent = False
    for i in range(len(law.parts)):
        now = step(
            law.parts[i],
            state[cut[i] : cut[i + 1]],
            t,
            x[blocks[i] : blocks[i + 1]],
            u[inputs[i] : inputs[i + 1]],
            sig[signals[i] : signals[i + 1]],
        )
        sent = sent or now
    return sent


class DecoupledLaw(NamedTuple):
    """The numbers of :class:`Decoupled`: the parts' kernels and the offsets (m + 1 each) of their slices.

    Part i sees ``x[blocks[i]:blocks[i+1]]``, writes ``u[inputs[i]:inputs[i+1]]`` and
    ``sig[signals[i]:signals[i+1]]`` and keeps ``state[states[i]:states[i+1]]``.
    """

    parts: tuple
    blocks: tuple
    inputs: tuple
    states: tuple
    signals: tuple
    reset = decoupled_reset
    step = decoupled_step


def _offsets(sizes) -> tuple[int, ...]:
    return tuple(accumulate((int(s) for s in sizes), initial=0))


def _restarts(law) -> bool:
    """Whether ``law`` restarts part of the plant's state (a kernel with ``jump``)."""
    return hasattr(type(getattr(law, "kernel", None)), "jump")


class Decoupled(KernelLaw):
    """u = (u_1(z_1), …, u_m(z_m)) for the state split into blocks of the given sizes.

    Parameters
    ----------
    controllers : sequence of controllers
        Each with its input size ``p``: laws with kernels (:class:`~ccbook.sim._kernels.KernelLaw`) or
        controllers of the reader's own (the controller protocol); the whole law runs compiled when
        every part is a kernel law and all parts' kernels are of one type, in plain Python otherwise.
    sizes : sequence of int
        Length of each block, in order; their sum is the plant's state size.
    names : sequence of str
        Suffix of each controller's signals: ``"u_0"`` of the controller named ``"x"`` is
        recorded as ``"u_0[x]"``.

    Examples
    --------
    >>> from ccbook import Linear
    >>> law = Decoupled([Linear([[1.0, 0.0]]), Linear([[0.0, 2.0]])], [2, 2], ["a", "b"])
    >>> law(0.0, (1.0, 2.0, 3.0, 4.0))
    (1.0, 8.0)
    """

    def __init__(self, controllers: Sequence, sizes: Sequence[int], names: Sequence[str]):
        self.controllers, self.names = tuple(controllers), tuple(names)
        sizes = tuple(int(s) for s in sizes)
        if not (len(self.controllers) == len(sizes) == len(self.names) > 0) or any(s <= 0 for s in sizes):
            raise InvalidInput("sizes", sizes, "needs one positive block size and one name per controller")
        missing = [name for law, name in zip(self.controllers, self.names) if not hasattr(law, "p")]
        if missing:
            raise InvalidInput("controllers", missing, "each controller needs its input size p")
        restarts = [name for law, name in zip(self.controllers, self.names) if _restarts(law)]
        if restarts:
            raise InvalidInput("controllers", restarts, "a law restarting the plant state cannot be a part")
        own = [tuple(getattr(law, "signal_names", ())) for law in self.controllers]
        self.signal_names = tuple(f"{key}[{name}]" for keys, name in zip(own, self.names) for key in keys)
        states = [getattr(law, "state_size", 0) for law in self.controllers]
        self.n, self.p, self.state_size = sum(sizes), sum(law.p for law in self.controllers), sum(states)
        parts = tuple(part(law) for law in self.controllers)
        self.compiled = all(compiled(law) for law in self.controllers) and _one_type(parts)
        self.kernel = DecoupledLaw(
            parts,
            _offsets(sizes),
            _offsets(law.p for law in self.controllers),
            _offsets(states),
            _offsets(len(keys) for keys in own),
        )
        self.reset()


def _one_type(parts: tuple) -> bool:
    """Whether numba sees the parts' kernels as one type (a tuple the compiled loop can index)."""
    return isinstance(numba.typeof(parts), numba.types.UniTuple)

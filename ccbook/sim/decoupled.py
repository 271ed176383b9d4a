"""A controller made of independent controllers acting on consecutive blocks of the state.

Chapter 6 designs one chapter-3 controller per subsystem (93) of the OMR and applies them side by
side: each sees its own block z_j = (q_j, q̇_j, x_rj) and sends its own input τ_j.
"""

from __future__ import annotations

from collections.abc import Sequence

from ccbook.errors import InvalidInput

__all__ = ["Decoupled"]


class Decoupled:
    """u = (u_1(z_1), …, u_m(z_m)) for the state split into blocks of the given sizes.

    Parameters
    ----------
    controllers : sequence of controllers
        Each follows the controller protocol (``reset()``, ``__call__(t, x) -> tuple``).
    sizes : sequence of int
        Length of each block, in order; their sum is the plant's state size.
    names : sequence of str
        Suffix of each controller's signals: ``"u_0"`` of the controller named ``"x"`` is
        recorded as ``"u_0[x]"``.
    record : bool
        Expose the controllers' signals (default). ``False`` exposes none, so the engine records
        nothing per step (about a third faster for the OMR's three laws).

    Examples
    --------
    >>> from ccbook.sim.controllers import Linear
    >>> law = Decoupled([Linear([[1.0, 0.0]]), Linear([[0.0, 2.0]])], [2, 2], ["a", "b"])
    >>> law(0.0, (1.0, 2.0, 3.0, 4.0))
    (1.0, 8.0)
    """

    def __init__(
        self, controllers: Sequence, sizes: Sequence[int], names: Sequence[str], *, record: bool = True
    ):
        self.controllers, self.names = tuple(controllers), tuple(names)
        sizes = tuple(int(s) for s in sizes)
        if not (len(self.controllers) == len(sizes) == len(self.names)) or any(s <= 0 for s in sizes):
            raise InvalidInput("sizes", sizes, "needs one positive block size and one name per controller")
        starts = [sum(sizes[:i]) for i in range(len(sizes))]
        self.blocks = tuple(slice(a, a + s) for a, s in zip(starts, sizes))
        self.n = sum(sizes)
        self._keys = tuple({} for _ in self.controllers)  # signal name → suffixed name, built once
        self.record = bool(record)  # without it there is no ``signals`` attribute: nothing is recorded
        self.reset()

    def reset(self) -> None:
        """Reset every controller."""
        for law in self.controllers:
            law.reset()
        if self.record:
            self.signals = {}

    def _inputs(self, t: float, x: tuple) -> tuple:
        out = []
        for law, block in zip(self.controllers, self.blocks):
            out += law(t, x[block])
        return tuple(out)

    def __call__(self, t: float, x: tuple) -> tuple:
        """Concatenate the blocks' inputs (the controller protocol)."""
        if not self.record:
            return self._inputs(t, x)
        out = []
        signals = {}
        for law, block, name, keys in zip(self.controllers, self.blocks, self.names, self._keys):
            out += law(t, x[block])
            own = law.signals if hasattr(law, "signals") else {}
            for key in own:
                suffixed = keys.get(key)
                if suffixed is None:
                    suffixed = keys[key] = f"{key}[{name}]"
                signals[suffixed] = own[key]
        self.signals = signals
        return tuple(out)

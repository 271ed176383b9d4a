"""A static picture of an Explore panel, for front ends without a widget manager."""

from __future__ import annotations

import base64
import io

__all__ = ["snapshot_html"]


def snapshot_html(fig, status: str, *, dpi: int = 80) -> str:
    """HTML with the panel's status line and a PNG of its figure.

    nbconvert's HTML and ``python -m ccbook html`` show this instead of the live panel (the panel puts
    it beside its widget view in the output's mime bundle).

    Parameters
    ----------
    fig : matplotlib Figure
    status : str
        The status line's HTML.
    dpi : int
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    picture = base64.b64encode(buf.getvalue()).decode("ascii")
    return (
        f"<div class='ccbook-snapshot'><div>{status}</div>"
        f"<img alt='Explore panel at its default setting' src='data:image/png;base64,{picture}'/></div>"
    )

"""The notebooks' LaTeX as MathML, made when the site is built: browsers draw MathML themselves, so a page
needs no MathJax (a script of megabytes that nbconvert's template loads from a CDN) and no network."""

from __future__ import annotations

from html import escape

from ...errors import SpsmError


class MathMissing(SpsmError):
    """latex2mathml, which turns the notebooks' LaTeX into MathML, is not installed."""


def tex_to_mathml(tex: str, display: bool = False) -> str:
    """``tex`` as one ``<math>`` element; LaTeX it cannot read stays as text in a ``<code>``, marked so."""
    try:
        from latex2mathml.converter import convert
    except ImportError:
        raise MathMissing(
            "the course site writes its math as MathML with latex2mathml, which is not installed: "
            "pip install 'spsm[site]'."
        ) from None
    try:
        return convert(tex.strip(), display="block" if display else "inline")
    except Exception:  # latex2mathml raises many kinds on LaTeX it does not know; the text is still worth reading
        delimiter = "$$" if display else "$"
        return f'<code class="spsm-tex">{escape(delimiter + tex + delimiter, quote=False)}</code>'

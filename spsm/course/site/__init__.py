"""The course as a static site (``spsm course --html DIR``): each notebook executed with its widget state
saved, rendered to HTML whose 3D views turn in the browser without a kernel.  ``build.py`` drives the steps:
``execute`` (nbclient), ``widgets`` (the state kept), ``render`` (nbconvert with ``files/page.html.j2``),
``mathml`` and ``links`` (inside each page), ``index`` (the front page) and ``assets`` (``static/``: the
scripts of ``vendor/``, third-party files kept as released, and pythreejs's bundle)."""

from .build import build_site

__all__ = ["build_site"]

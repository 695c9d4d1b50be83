"""The notebooks' links, pointed at the site's pages: ``NN_name.ipynb`` becomes ``NN_name.html`` and
``glossary.md#term`` becomes ``glossary.html#term``.  A relative link to anything the site does not hold
(``../docs/results.md``, or a notebook left out of a partial site) keeps its text but is no longer a link,
so every link on a page opens something; web addresses stay as they are."""

from __future__ import annotations

import posixpath
import re
from urllib.parse import urlsplit

NOTEBOOK = re.compile(r"^(?:\./)?(?:notebooks/)?(\d\d_[A-Za-z0-9_-]+)\.ipynb$")
GLOSSARY = re.compile(r"^(?:\./)?(?:notebooks/)?glossary\.md$")


def site_href(href: str, pages: set[str]) -> str | None:
    """Where ``href`` points on the site (``pages``: its file names), or None when the site does not hold it."""
    parts = urlsplit(href)
    if parts.scheme or parts.netloc or not parts.path:  # a web address, mailto:, or #a-place-on-this-page
        return href
    fragment = f"#{parts.fragment}" if parts.fragment else ""
    if parts.path in pages:
        return parts.path + fragment
    for pattern, page in ((NOTEBOOK, None), (GLOSSARY, "glossary")):
        match = pattern.match(parts.path)
        if match:
            name = f"{page or match[1]}.html"
            return name + fragment if name in pages else None
    return None


def elsewhere(href: str) -> str:
    """The title of a link's text that the site does not hold: the file it named, from the repository's top."""
    path = posixpath.normpath(posixpath.join("notebooks", urlsplit(href).path))
    return f"{path} in the spsm repository (not part of this site)"


def rewrite_links(soup, pages: set[str]) -> int:
    """Point every ``<a href>`` of ``soup`` (BeautifulSoup) at the site; returns how many lost their link."""
    unlinked = 0
    for a in soup.find_all("a", href=True):
        target = site_href(a["href"], pages)
        if target is not None:
            a["href"] = target
            continue
        title = elsewhere(a["href"])
        a.name = "span"
        a.attrs = {"class": "spsm-elsewhere", "title": title}
        unlinked += 1
    return unlinked

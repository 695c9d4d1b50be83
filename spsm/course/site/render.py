"""One page of the course site from one notebook: nbconvert's HTML exporter with the site's template
(``site/files/page.html.j2``: scripts from ``static/``, no CDN, the course's navigation), math written
as MathML (``mathml.py``) and links pointed at the site's pages (``links.py``)."""

from __future__ import annotations

import logging
from pathlib import Path

from .links import rewrite_links
from .mathml import tex_to_mathml

FILES = Path(__file__).resolve().parent / "files"  # the site's own template and styles
VENDOR = Path(__file__).resolve().parent / "vendor"  # third-party scripts, kept as released
TEMPLATE = FILES / "page.html.j2"
# the widget renderer (html-manager's embed-amd.js), loaded after the page by nbconvert's template
WIDGET_RENDERER = "static/embed-amd.js"


def exporter():
    """The site's HTML exporter (nbconvert imported here: ``import spsm`` stays light)."""
    import jinja2
    from nbconvert import HTMLExporter
    from nbconvert.filters.markdown_mistune import IPythonRenderer, MarkdownWithMath

    class MathMLRenderer(IPythonRenderer):
        """nbconvert's markdown renderer, but math becomes MathML instead of text left for MathJax."""

        def block_math(self, body: str) -> str:
            return tex_to_mathml(body, display=True)

        def inline_math(self, body: str) -> str:
            return tex_to_mathml(body, display=False)

        def latex_environment(self, name: str, body: str) -> str:
            return tex_to_mathml(f"\\begin{{{name}}}{body}\\end{{{name}}}", display=True)

    class SiteExporter(HTMLExporter):
        @jinja2.pass_context
        def markdown2html(self, context, source):
            cell = context.get("cell", {})
            renderer = MathMLRenderer(
                escape=False,
                attachments=cell.get("attachments", {}),
                embed_images=True,
                path=context.get("resources", {}).get("metadata", {}).get("path", ""),
                anchor_link_text=self.anchor_link_text,
                exclude_anchor_links=self.exclude_anchor_links,
                **self.lexer_options,
            )
            return MarkdownWithMath(renderer=renderer).render(source)

    quiet = logging.getLogger("spsm.course.site")
    quiet.setLevel(logging.ERROR)  # nbconvert warns of every figure without alt text, page after page
    return SiteExporter(
        template_name="lab",
        template_file=str(TEMPLATE),
        embed_images=True,
        widget_renderer_url=WIDGET_RENDERER,
        require_js_url="static/require.js",
        mathjax_url="",
        mermaid_js_url="",
        mermaid_layout_elk_js_url="",
        jupyter_widgets_base_url="static/no-cdn/",
        log=quiet,
    )


def render_page(exporter, nb, title: str, site: dict, pages: set[str]) -> tuple[str, int]:
    """(HTML, links unlinked) of ``nb`` as a page titled ``title``; ``site`` holds its ``previous`` /
    ``next`` ({href, title} or None) and ``banner``, ``pages`` the file names the site holds."""
    from bs4 import BeautifulSoup

    html, _ = exporter.from_notebook_node(nb, resources={"metadata": {"name": title}, "spsm": site})
    soup = BeautifulSoup(html, features="html.parser")
    unlinked = rewrite_links(soup, pages)
    return str(soup), unlinked

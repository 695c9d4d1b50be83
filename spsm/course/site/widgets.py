"""The saved widget state of an executed notebook, made fit for a page without a kernel.

The state holds every widget alive when the kernel stopped; only those a cell displays are kept (the rest
would only make the page heavier).  A 3D view is a tree with a pythreejs Renderer: three.js draws it in
the browser and its OrbitControls turn and zoom it there.  Sliders, check boxes and menus act through
Python callbacks, which a static page cannot run: they are greyed out (``disabled``), keep the value
of the saved frame, and a short note under the view says so.  A control that a ``jslink`` ties to
another widget works in the browser alone and is left as it is.
"""

from __future__ import annotations

from html import escape

STATE = "application/vnd.jupyter.widget-state+json"
VIEW = "application/vnd.jupyter.widget-view+json"
REF = "IPY_MODEL_"
CONTROLS = "@jupyter-widgets/controls"
LINKS = ("LinkModel", "DirectionalLinkModel")


def _refs(value) -> list[str]:
    """The model ids a state value refers to (``"IPY_MODEL_<id>"``, possibly inside lists and dicts)."""
    if isinstance(value, str):
        return [value[len(REF) :]] if value.startswith(REF) else []
    if isinstance(value, dict):  # an Output widget's outputs name their widget views by model_id
        view = value.get(VIEW)
        own = [view["model_id"]] if isinstance(view, dict) and "model_id" in view else []
        return own + [r for v in value.values() for r in _refs(v)]
    if isinstance(value, list | tuple):
        return [r for v in value for r in _refs(v)]
    return []


def reachable(models: dict, roots) -> list[str]:
    """The ids of ``roots`` and of every model they refer to, directly or not (depth first, each once)."""
    seen, todo = {}, list(roots)
    while todo:
        mid = todo.pop()
        if mid in seen or mid not in models:
            continue
        seen[mid] = True
        todo.extend(reversed(_refs(models[mid].get("state", {}))))
    return list(seen)


def _linked(models: dict) -> set[str]:
    """Models that a jslink / jsdlink drives in the browser (both ends of a link, the source of a directional one)."""
    found = set()
    for m in models.values():
        state = m.get("state", {})
        if m.get("model_name") in LINKS:
            ends = ("source", "target") if m["model_name"] == "LinkModel" else ("source",)
            found.update(r for end in ends for r in _refs(state.get(end)))
    return found


def needs_python(models: dict, ids) -> list[str]:
    """The controls among ``ids`` whose effect needs a kernel: every interactive control not driven by a jslink."""
    linked = _linked(models)
    return [
        i
        for i in ids
        if models[i].get("model_module") == CONTROLS and "disabled" in models[i].get("state", {}) and i not in linked
    ]


def is_3d(models: dict, ids) -> bool:
    return any(models[i].get("model_name") == "RendererModel" for i in ids)


def note_html(models: dict, controls: list[str], three_d: bool) -> str:
    """The note under a view whose controls need Python."""
    names = [models[i]["state"].get("description") or "" for i in controls]
    names = [n for n in dict.fromkeys(names) if n]
    which = f"Its controls ({', '.join(names)})" if names else "Its controls"
    turn = "Drag the view to turn it, scroll to zoom. " if three_d else ""
    return (
        f'<div class="spsm-static-note">{turn}{escape(which)} need a running Python kernel: '
        "on this page they show the frame saved when the site was built.</div>"
    )


def prepare(nb) -> dict:
    """Keep the displayed widgets' state, grey out the controls that need Python and note them; in place.

    Returns the counts: ``views`` (widget views displayed), ``views_3d`` (of them, three.js scenes),
    ``notes`` (views with a note), ``models`` (kept of ``models_saved``).
    """
    widgets = nb.metadata.get("widgets", {}).get(STATE)
    counts = {"views": 0, "views_3d": 0, "notes": 0, "models": 0, "models_saved": 0}
    if not widgets:
        nb.metadata.pop("widgets", None)
        return counts
    models = widgets["state"]
    counts["models_saved"] = len(models)
    roots = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        outputs = []
        for output in cell.get("outputs", []):
            outputs.append(output)
            view = output.get("data", {}).get(VIEW)
            if not view or view.get("model_id") not in models:
                continue
            ids = reachable(models, [view["model_id"]])
            roots.append(view["model_id"])
            three_d = is_3d(models, ids)
            counts["views"] += 1
            counts["views_3d"] += three_d
            controls = needs_python(models, ids)
            if controls:
                for i in controls:
                    models[i]["state"]["disabled"] = True
                outputs.append(
                    {
                        "output_type": "display_data",
                        "metadata": {},
                        "data": {"text/html": note_html(models, controls, three_d)},
                    }
                )
                counts["notes"] += 1
        cell.outputs = outputs
    keep = set(reachable(models, roots))
    # a jslink touching a shown widget runs in the browser: it stays, with whatever it ties that widget to
    links = [i for i, m in models.items() if m.get("model_name") in LINKS and set(_refs(m.get("state"))) & keep]
    keep |= set(reachable(models, links))
    widgets["state"] = {i: m for i, m in models.items() if i in keep}
    counts["models"] = len(widgets["state"])
    if not widgets["state"]:
        nb.metadata.pop("widgets", None)
    return counts

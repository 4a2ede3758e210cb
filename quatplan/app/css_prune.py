"""A style sheet cut down to what some pages can use (:func:`prune_css`): the report's copy of
JupyterLab's notebook style keeps only the rules its pages can match."""

from __future__ import annotations

import re

_FUNCTIONAL = re.compile(r":(?:not|is|where|has|matches|-webkit-any)\(")
_CLASS = re.compile(r"\.(-?[_a-zA-Z][\w-]*)")
_ID = re.compile(r"#(-?[_a-zA-Z][\w-]*)")
_VAR = re.compile(r"var\(\s*(--[\w-]+)")
_CLASS_ATTR = re.compile(r"\bclass=\"([^\"]*)\"")
_ID_ATTR = re.compile(r"\bid=\"([^\"]*)\"")


def _split_selectors(text: str):
    """Split a selector list at its top-level commas."""
    parts, depth, start = [], 0, 0
    for j, ch in enumerate(text):
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(text[start:j])
            start = j + 1
    parts.append(text[start:])
    return [p.strip() for p in parts if p.strip()]


def _outside_functions(selector: str) -> str:
    """The selector without the arguments of :not(), :is(), ... (they need not match)."""
    out, j = [], 0
    for m in _FUNCTIONAL.finditer(selector):
        if m.start() < j:
            continue
        out.append(selector[j : m.start()])
        depth, k = 1, m.end()
        while k < len(selector) and depth:
            depth += {"(": 1, ")": -1}.get(selector[k], 0)
            k += 1
        j = k
    out.append(selector[j:])
    return "".join(out)


def prune_css(css: str, pages) -> str:
    """Keep the rules of ``css`` that can match an element of ``pages``, and the custom
    properties those rules use.

    A selector is kept unless it names a class or id that no page has (classes inside
    ``:not()``, ``:is()``, ... do not count), so the pruning is conservative: it can keep a
    rule that matches nothing, never drop one that matches. ``@media`` and ``@supports``
    blocks are pruned inside; other at-rules are kept. A custom property is kept when a kept
    rule or a page (its own ``<style>``) uses it, directly or through another. Comments go.

    Parameters
    ----------
    css : str
    pages : iterable of str
        The HTML of every page that loads the style.

    Returns
    -------
    str
    """
    import tinycss2

    classes, ids, page_vars = _page_names(pages)
    tree = _prune_rules(
        tinycss2.parse_stylesheet(css, skip_comments=True, skip_whitespace=True), classes, ids
    )
    return _render(tree, _used_properties(tree, page_vars)) + "\n"


def _page_names(pages):
    """The classes, ids and custom properties (``var(--x)`` in their own styles) of ``pages``."""
    classes, ids, page_vars = set(), set(), set()
    for text in pages:
        for attr in _CLASS_ATTR.findall(text):
            classes.update(attr.split())
        ids.update(_ID_ATTR.findall(text))
        page_vars.update(_VAR.findall(text))  # the pages' own styles (pygments) use them too
    return classes, ids, page_vars


def _keep_selector(sel: str, classes, ids) -> bool:
    """Whether every class and id ``sel`` names (outside :not(), :is(), ...) is on a page."""
    core = _outside_functions(sel)
    return all(c in classes for c in _CLASS.findall(core)) and all(
        i in ids for i in _ID.findall(core)
    )


def _prune_rules(rules, classes, ids) -> list:
    """The rules (tinycss2 nodes) that can match, as a tree of ``["rule", selectors,
    declarations]``, ``["block", "@media ...", inner]`` and ``["raw", text]`` nodes."""
    import tinycss2

    kept = []
    for rule in rules:
        if rule.type == "qualified-rule":
            sels = [
                s
                for s in _split_selectors(tinycss2.serialize(rule.prelude))
                if _keep_selector(s, classes, ids)
            ]
            if sels:
                decls = [
                    d
                    for d in tinycss2.parse_blocks_contents(
                        rule.content, skip_comments=True, skip_whitespace=True
                    )
                    if d.type == "declaration"
                ]
                kept.append(["rule", ",".join(sels), decls])
        elif rule.type == "at-rule":
            name = rule.lower_at_keyword
            prelude = tinycss2.serialize(rule.prelude).strip()
            if name in ("media", "supports") and rule.content is not None:
                inner = _prune_rules(
                    tinycss2.parse_rule_list(
                        rule.content, skip_comments=True, skip_whitespace=True
                    ),
                    classes,
                    ids,
                )
                if inner:
                    kept.append(["block", f"@{name} {prelude}", inner])
            else:
                kept.append(["raw", tinycss2.serialize([rule]).strip()])
    return kept


def _walk(nodes):
    """The rule nodes of a pruned tree, inside blocks too."""
    for node in nodes:
        if node[0] == "rule":
            yield node
        elif node[0] == "block":
            yield from _walk(node[2])


def _used_properties(tree, page_vars) -> set:
    """The custom properties the kept rules or the pages use, directly or through another."""
    import tinycss2

    defs, used = {}, set(page_vars)
    for node in _walk(tree):
        for d in node[2]:
            value = tinycss2.serialize(d.value)
            if d.name.startswith("--"):
                defs.setdefault(d.name, []).append(value)
            else:
                used.update(_VAR.findall(value))
    todo = list(used)
    while todo:
        for value in defs.get(todo.pop(), ()):
            for name in _VAR.findall(value):
                if name not in used:
                    used.add(name)
                    todo.append(name)
    return used


def _render(nodes, used) -> str:
    """A pruned tree as CSS, without the custom properties nothing ``used``."""
    import tinycss2

    out = []
    for node in nodes:
        if node[0] == "raw":
            out.append(node[1])
        elif node[0] == "block":
            inner = _render(node[2], used)
            if inner:
                out.append(f"{node[1]}{{\n{inner}\n}}")
        else:
            body = ";".join(
                f"{d.name}:{tinycss2.serialize(d.value).strip()}"
                + ("!important" if d.important else "")
                for d in node[2]
                if not d.name.startswith("--") or d.name in used
            )
            if body:
                out.append(f"{node[1]}{{{body}}}")
    return "\n".join(out)

"""The claims table of the report: well-formed, pointing at real sections, numbers that hold."""

import re

import nbformat
import numpy as np
from support import ROOT

from quatplan.app import paper
from quatplan.app.claims import CLAIMS, VERDICTS, Claim
from quatplan.app.html_report import markdown_heading_text


def headings(notebook):
    nb = nbformat.read(ROOT / "notebooks" / f"{notebook}.ipynb", as_version=4)
    return [
        line.lstrip("#").strip()
        for cell in nb.cells
        if cell.cell_type == "markdown"
        for line in cell.source.splitlines()
        if re.match(r"#{1,6} ", line)
    ]


def test_verdicts_are_the_four_words():
    assert VERDICTS == (
        "reproduced",
        "reproduced with errata",
        "not reproduced",
        "refuted in general",
    )
    assert all(c.verdict in VERDICTS for c in CLAIMS)
    assert {c.verdict for c in CLAIMS} == set(VERDICTS)  # each is used


def test_every_claim_names_an_existing_notebook_and_heading():
    for c in CLAIMS:
        assert isinstance(c, Claim) and all(isinstance(v, str) and v.strip() for v in c[:6])
        for notebook, section in c.also:
            assert section in headings(notebook), (c.claim, notebook, section)
        assert (ROOT / "notebooks" / f"{c.notebook}.ipynb").is_file(), c.claim
        assert c.section in headings(c.notebook), (c.claim, c.section)


def test_headings_as_the_page_shows_them():
    # the index matches sections by the text nbconvert renders (markdown and entities undone)
    assert (
        markdown_heading_text('"Simpler and cheaper"? Operation counts and timing')
        == '"Simpler and cheaper"? Operation counts and timing'
    )
    assert (
        markdown_heading_text("Eq. (7): $v_1 = Q v_0 Q^{-1}$ rotates a vector")
        == "Eq. (7): $v_1 = Q v_0 Q^{-1}$ rotates a vector"
    )


def test_the_rows_the_lead_asked_for():
    by_claim = {c.claim: c for c in CLAIMS}
    expected = {
        "Eq. (10), the Hopf map": "reproduced with errata",
        "Table 1: SLERP (eq. 8) and its Hopf points": "reproduced with errata",
        "Auxiliary quaternions $S_1$ and $S_3$ (eq. 9)": "reproduced",
        "Auxiliary quaternion $S_2$ (eq. 9)": "not reproduced",
        "Table 2: SQUAD (eq. 9) and its Hopf points": "not reproduced",
        "Eq. (13), the construction curve": "reproduced",
        "The Hopf map against the construction curve": "reproduced",
        "Fig. 2: smoothness read by eye": "refuted in general",
        "SQUAD against SLERP": "reproduced",
    }
    assert {k: by_claim[k].verdict for k in expected} == expected
    assert len({c.claim for c in CLAIMS}) == len(CLAIMS)


def _quadruples(text):
    return [
        tuple(float(v) for v in m.split(","))
        for m in re.findall(r"\((-?\d+(?:\.\d+)?(?:, -?\d+(?:\.\d+)?){3})\)", text)
    ]


def test_s2_numbers_are_the_package_numbers():
    c = next(c for c in CLAIMS if c.claim.startswith("Auxiliary quaternion $S_2$"))
    (printed,) = _quadruples(c.paper_says)
    ours = _quadruples(c.we_find)[0]
    np.testing.assert_allclose(printed, paper.PRINTED_CONTROLS[1], atol=0)
    computed = paper.example_results()["controls"][1]
    computed = computed * np.sign(computed[0])
    np.testing.assert_allclose(ours, np.round(computed, 4), atol=0)


def test_key_quaternion_numbers_are_the_printed_ones():
    c = next(c for c in CLAIMS if c.claim.startswith("Key quaternions"))
    np.testing.assert_allclose(_quadruples(c.paper_says), paper.PRINTED_KEYS, atol=0)


# ---- every number a row quotes is shown, as computed, in its evidence sections --------------

#: Numbers in a row's text that are names, not results: equation, notebook, figure, table and
#: section numbers, "7-pose", and the digits of formulas inside $...$ (subscripts, powers,
#: coefficients such as the 2 of 2(wx + yz)).
_REFERENCE = re.compile(
    r"\b(?:[Ee]qs?\.|[Nn]otebooks?|Figs?\.|Tables?|[Ss]ections?)\s*\(?\d+"
    r"(?:\.\d+)?\)?(?:\s*(?:-|and|,)\s*\(?\d+\)?)*|\b\d+-pose\b"
)
_FORMULA_DIGITS = re.compile(r"[_^]\{?\d+\}?|(?<![\d.])\d+(?=\s*\(|[A-Za-z\\])")
_NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?%?")


def quoted_numbers(text):
    """The numbers a claims row quotes as results (see _REFERENCE)."""
    text = _REFERENCE.sub(" ", text)
    text = re.sub(r"\$[^$]*\$", lambda m: _FORMULA_DIGITS.sub(" ", m.group(0)), text)
    return _NUMBER.findall(text)


def section_outputs(notebook, section):
    """The text of every output of the cells under a heading, up to the next heading of its
    level or above (what the notebook computed there, not what its prose says)."""
    nb = nbformat.read(ROOT / "notebooks" / f"{notebook}.ipynb", as_version=4)
    out, inside, level = [], False, None
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                m = re.match(r"(#{1,6}) (.*)", line)
                if m and m.group(2).strip() == section:
                    inside, level = True, len(m.group(1))
                elif m and inside and len(m.group(1)) <= level:
                    inside = False
            continue
        if inside:
            for o in cell.get("outputs", []):
                out.append("".join(o.get("text", "")))
                for mime, v in o.get("data", {}).items():
                    if mime.startswith("text/"):
                        out.append("".join(v) if isinstance(v, list) else v)
    return "\n".join(out)


def _decimals(token):
    digits = token.rstrip("%")
    return len(digits.split(".")[1]) if "." in digits else 0


def shown(token, text):
    """Whether the number ``token`` of a claims row is in ``text``, to the digits it quotes:
    ``0.149`` matches a printed 0.1487, ``21%`` a printed 0.213 or 21.3%, ``4e-5`` a printed
    4.0e-05, ``180`` a printed 180.000."""
    printed = [
        (m.group(0), float(m.group(0).rstrip("%")))
        for m in re.finditer(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?%?", text)
    ]
    value = float(token.rstrip("%"))
    if "e" in token:
        return any(float(f"{v:.0e}") == value for _, v in printed)
    d = _decimals(token)
    candidates = []
    for raw, v in printed:
        candidates.append(v)
        if token.endswith("%") and not raw.endswith("%"):
            candidates.append(100 * v)  # a fraction printed, a percentage quoted
    return any(abs(round(c, d) - value) < 1e-9 * max(1.0, abs(value)) for c in candidates)


def test_quoted_numbers_are_what_the_text_quotes():
    assert quoted_numbers(
        "jumps by 2.038 rad at K (notebook 07), eq. (9)'s $S_2$, 7-pose, "
        "$X = 2(wx + yz)$, $(0.7252, -0.1104)$, by 21%, 1e-5 and 1024"
    ) == ["2.038", "0.7252", "-0.1104", "21%", "1e-5", "1024"]
    assert shown("0.149", "ours 0.1487") and not shown("0.149", "ours 0.1482")
    assert shown("21%", "printed S2   : 0.213") and shown("103%", "1.027")
    assert shown("4e-5", "beyond by 4e-05") and not shown("4e-5", "beyond by 5e-05")
    assert shown("1024", "of 1024 readings") and not shown("1024", "1025")


def test_every_number_a_row_quotes_is_in_its_evidence():
    missing = []
    for c in CLAIMS:
        text = "\n".join(section_outputs(nb, sec) for nb, sec in ((c.notebook, c.section), *c.also))
        assert text.strip(), (c.claim, "its sections have no outputs")
        missing += [(c.claim, n) for n in quoted_numbers(c.we_find) if not shown(n, text)]
    assert not missing, missing


def test_each_papers_rows_stand_together_and_the_index_heads_each_paper():
    from quatplan.app.claims import PAPERS
    from quatplan.app.html_report import index_html

    order = [c.paper for c in CLAIMS]
    assert set(order) == set(PAPERS) and order == sorted(order, key=list(PAPERS).index)
    assert all(c.notebook == "10-c2-paper-example" for c in CLAIMS if c.paper == "c2")
    entries = [
        {
            "page": f"{nb}.html",
            "notebook": nb,
            "title": nb,
            "summary": "",
            "download": "",
            "headings": [
                (2, f"s{j}", s, s)
                for j, s in enumerate(
                    sorted(
                        {
                            sec
                            for c in CLAIMS
                            if c.notebook == nb
                            for _, sec in ((c.notebook, c.section), *c.also)
                        }
                    )
                )
            ],
        }
        for nb in dict.fromkeys(c.notebook for c in CLAIMS)
    ]
    page = index_html(entries)
    for heading, anchor, _ in PAPERS.values():
        assert f'<h2 id="{anchor}">' in page and heading.replace("'", "&#x27;") in page
    assert page.count('<table class="qp-claims">') == len(PAPERS)
    assert page.index('id="claims"') < page.index('id="claims-c2"') < page.index('id="notebooks"')
    # without the C2 paper's notebook, only the seed paper's table and heading
    page = index_html([e for e in entries if e["notebook"] != "10-c2-paper-example"])
    assert 'id="claims-c2"' not in page and page.count('<table class="qp-claims">') == 1

"""``python -m quatplan example``: the paper's welding example recomputed beside its printed
values."""

from __future__ import annotations

from .. import paper
from ..tables import format_segment_table, format_vectors


def example_report() -> str:
    """The text that ``python -m quatplan example`` prints."""
    r = paper.example_results()
    names = [f"Q{i + 1}" for i in range(3)]
    snames = [f"S{i + 1}" for i in range(3)]
    out = [
        "quatplan: the welding example of PU Ya-song et al. (2020), Section 3, recomputed",
        "Key poses: " + "; ".join(f"{a:g} deg about {tuple(ax)}" for ax, a in paper.PAPER_POSES),
        "Conventions: (w, x, y, z), Hamilton product; the paper's q0 is w. "
        "'*': beyond the print's rounding, max|d| > 0.0005.",
        "",
        str(format_vectors("Key quaternions (eq. 6)", names, r["keys"], paper.PRINTED_KEYS)),
        "",
        str(
            format_vectors(
                "Auxiliary quaternions (eq. 9)", snames, r["controls"], paper.PRINTED_CONTROLS
            )
        ),
        "",
        str(
            format_segment_table(
                "Table 1: SLERP (eq. 8) and Hopf map (eq. 10)",
                r["table1_q"],
                r["table1_hopf"],
                paper.PAPER_T,
                printed_q=paper.PRINTED_TABLE1_Q,
                printed_p=paper.PRINTED_TABLE1_HOPF,
            )
        ),
        "",
        str(
            format_segment_table(
                "Table 2: SQUAD (eq. 9) with the S2 of eq. (9), and Hopf map",
                r["table2_q"],
                r["table2_hopf"],
                paper.PAPER_T,
                printed_q=paper.PRINTED_TABLE2_Q,
                printed_p=paper.PRINTED_TABLE2_HOPF,
            )
        ),
        "",
        "The printed S2 does not follow from eq. (9); the printed Table 2 follows the printed S2."
        " See README, 'Differences from the paper'.",
    ]
    return "\n".join(out)

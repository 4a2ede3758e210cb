"""quatplan's application: the reproduction of the paper and the tools built on the core.

The core (``import quatplan``) needs numpy and scipy only. This subpackage holds what reads,
draws and reports: the paper's data and claims (:mod:`~quatplan.app.paper`,
:mod:`~quatplan.app.claims`, :mod:`~quatplan.app.examples`, :mod:`~quatplan.app.c2paper`,
:mod:`~quatplan.app.counterexamples`), the symbolic derivations (:mod:`~quatplan.app.symbolic`,
sympy), the figures (:mod:`~quatplan.app.plotting`, :mod:`~quatplan.app.tool_plots`,
matplotlib and plotly), the tables, the HTML report (:mod:`~quatplan.app.html_report`,
nbconvert), the check page and the command line (:mod:`~quatplan.app.cli`). Install it with
``pip install quatplan[app]``; ``requirements.txt`` pins everything it needs. Nothing in the
core imports it.
"""

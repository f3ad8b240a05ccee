"""Write the landing page of a results folder, ``<folder>/index.html`` (default: results/):
a link to every report and plan in it, with each report's verdict.

    python scripts/write_results_index.py [FOLDER]

Run it after regenerating any report (``anmrehab reproduce …``, ``anmrehab compare …``,
``anmrehab plan …``); the page is made from the files alone, so the same folder gives the same
page (``tests/report/test_index.py`` checks that the committed one is up to date).

It also writes ``plotly.min.js`` beside every plan page that lacks it: the committed plans
leave out that 4.8 MB bundle (it ships inside the installed ``plotly`` package), and their
interactive 3-D view needs it.
"""

import sys
from pathlib import Path

from anmrehab.plan.views.html import write_missing_bundles
from anmrehab.report.index import write_index

RESULTS = Path(__file__).parents[1] / "results"

if __name__ == "__main__":
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else RESULTS
    if not folder.is_dir():
        sys.exit(f"write_results_index: {folder} is not a folder")
    for bundle in write_missing_bundles(folder):
        print(f"wrote {bundle}")
    print(f"wrote {write_index(folder)}")

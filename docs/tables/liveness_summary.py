#!/usr/bin/env python3
"""README.md, "Liveness": the rows of docs/liveness.md's "Measured" table (liveness_results.py,
which says how each cell is made, and that the RVO2 column is a reference measured outside this
project, kept as a label), run again for README.md."""
import sys

from doctable import main
from liveness_results import HEADER, ROWS

if __name__ == "__main__":
    sys.exit(main("liveness_summary", "README.md", HEADER, ROWS))

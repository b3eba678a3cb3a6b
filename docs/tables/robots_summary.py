#!/usr/bin/env python3
"""README.md, "Robots that turn": the rows of docs/robots.md's "Measured" table
(robots_results.py, which says how each cell is made), run again for README.md."""
import sys

from doctable import main
from robots_results import HEADER, ROWS

if __name__ == "__main__":
    sys.exit(main("robots_summary", "README.md", HEADER, ROWS))

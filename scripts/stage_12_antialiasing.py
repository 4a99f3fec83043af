"""Stage 12: 2x2 supersampling at the quarter-cell centres.

Renders scenes/stages/12_antialiasing.xml to out/12_antialiasing.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 12".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

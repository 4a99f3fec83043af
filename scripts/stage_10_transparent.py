"""Stage 10: a pass-through transparent green sphere (rays go straight through).

Renders scenes/stages/10_transparent.xml to out/10_transparent.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 10".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

"""Stage 9: a side wall with the brief's procedural pattern ((int(y) + int(z)) % 2).

Renders scenes/stages/09_checker.xml to out/09_checker.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 09".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

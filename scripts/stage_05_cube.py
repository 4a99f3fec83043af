"""Stage 5: an orange cube made of six rectangles.

Renders scenes/stages/05_cube.xml to out/05_cube.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 05".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

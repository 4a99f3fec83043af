"""Stage 1: object colours only: no light, ambient 1 (the scene before lighting).

Renders scenes/stages/01_flat.xml to out/01_flat.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 01".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

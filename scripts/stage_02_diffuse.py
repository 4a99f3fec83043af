"""Stage 2: one point light at (15, 20, -20): ambient 0.2 + Lambert diffuse, no shadows.

Renders scenes/stages/02_diffuse.xml to out/02_diffuse.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 02".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

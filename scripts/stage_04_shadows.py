"""Stage 4: hard shadows: a shadow ray toward the light from every hit.

Renders scenes/stages/04_shadows.xml to out/04_shadows.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 04".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

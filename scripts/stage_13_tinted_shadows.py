"""Stage 13: tinted shadows: the transparent sphere and the glass cast dimmer, coloured shadows.

Renders scenes/stages/13_tinted_shadows.xml to out/13_tinted_shadows.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 13".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

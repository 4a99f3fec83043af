"""Stage 8: a glass sphere (ior 1.5): refraction through both interfaces, Fresnel split.

Renders scenes/stages/08_refraction.xml to out/08_refraction.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 08".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

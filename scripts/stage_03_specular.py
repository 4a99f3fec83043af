"""Stage 3: Phong specular highlights (ks = 1, exponent 50) on the spheres.

Renders scenes/stages/03_specular.xml to out/03_specular.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 03".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

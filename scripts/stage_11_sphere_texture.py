"""Stage 11: a sphere with an image texture by the brief's asin mapping.

Renders scenes/stages/11_sphere_texture.xml to out/11_sphere_texture.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 11".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

"""Stage 6: the floor textured by the brief's planar mapping.

Renders scenes/stages/06_floor_texture.xml to out/06_floor_texture.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 06".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

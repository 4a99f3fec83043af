"""Stage 7: the big sphere becomes a reflective grey mirror.

Renders scenes/stages/07_mirror_sphere.xml to out/07_mirror_sphere.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
What it adds, what to look for and what to try: docs/course.md, "Stage 07".
"""

import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

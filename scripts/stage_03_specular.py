"""Stage 3: Phong specular highlights (ks = 1, exponent 50) on the spheres.

Renders scenes/stages/03_specular.xml to out/03_specular.exr and .png and prints its statistics line.
Options: --size WxH, --variant V, --out DIR.
"""
import sys

from whitted.tools.cli import run_stage

sys.exit(run_stage(__file__))

"""The layers of an image split by effect (the whitted integrator's ``layers`` parameter,
``whitted render --layers``), in their order in the AOVs and the EXR. They sum to the image.

One copy, read by the integrator, the image files and the command line; standard library only.
"""

LAYERS = ("emitted", "ambient", "direct", "reflection", "refraction", "passthrough")

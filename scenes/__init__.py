"""The shipped scenes, installed with the package as ``whitted.shipped_scenes`` (data only: see
`whitted.shipped`, which finds them wherever the package is)."""

"""BSDFs: `phong` (the brief's Phong material with mirror reflectivity) and `passthrough`."""

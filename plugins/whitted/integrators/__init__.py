"""Integrators: `whitted`, the Whitted-style recursive ray tracer."""

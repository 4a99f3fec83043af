"""What every plugin of ours needs from Mitsuba: "is it ours?" (`classes`; `whitted.registry`
registers them per variant), reading and checking their parameters (`params`), choosing a variant safely
(`variant`), and a pixel's footprint, which our textures and the integrator both measure
(`footprint`)."""

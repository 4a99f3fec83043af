"""What every plugin of ours needs from Mitsuba: registering them per variant (`registry`), "is it
ours?" (`classes`), reading and checking their parameters (`params`), choosing a variant safely
(`variant`), and a pixel's footprint, which our textures and the integrator both measure
(`footprint`)."""

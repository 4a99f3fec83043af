"""The tolerances of ``whitted check`` (`whitted.tools.check` says what they were measured on): one
copy, read by the check and by its ``--help``, which must not load numpy to print them."""

DE_LIMIT = 5.0  # CIEDE2000 over which a pixel is off
SHARE_LIMIT = 0.0005  # share of the pixels that may be off (0.05 %), and never fewer than 1 pixel
MEAN_LIMIT = 0.4  # mean CIEDE2000 to the scene's colours, over all pixels

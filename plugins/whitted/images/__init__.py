"""Image files and colour, for both engines (neither Mitsuba nor Dr.Jit is imported here):

- `whitted.images.colour`: the sRGB curve (colour-science) and 8-bit pixels of it;
- `whitted.images.png`, `whitted.images.exr`: PNG and JPEG (Pillow), EXR (OpenEXR);
- `whitted.images.textures`: texture files read as Mitsuba's ``bitmap`` reads them;
- `whitted.images.save`: a render's EXR and PNG, `whitted.images.atomic`: files written whole.
"""

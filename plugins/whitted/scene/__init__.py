"""The scene file as written, for both engines (neither Mitsuba nor numpy is imported here): the
file read once with its ``<default>``s and ``<include>``s (`file`), the values Mitsuba would take
silently but cannot render (`checks`), and the scenes that ship with the package (`shipped`)."""

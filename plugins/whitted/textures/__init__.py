"""Textures: `planar` (the brief's floor mapping), `spheremap` (asin sphere mapping), `checker3d`."""

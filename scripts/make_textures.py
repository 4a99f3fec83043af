"""Make the scenes' texture images (nothing is downloaded): scenes/textures/*.png.

- floor.png: warm stone tiles with grout lines, 4 x 4 tiles (the planar floor texture).
- globe.png: a made-up "planet" in latitude/longitude bands with a grid every 1/8 and a white
  north cap, so the orientation of the asin sphere mapping can be read off the render.
- sky.exr: an environment map (latitude-longitude, linear float): a blue sky over a grey-brown
  ground, brighter toward the horizon, with a sun 30 degrees up (for the material preview).
- sun_horizon.exr: the same sky with the sun on the horizon, half of it below (a hard case).
- bumps.png: smooth random bumps, grey, for Mitsuba's ``bumpmap``.

Run it again after changing it: `python scripts/make_textures.py`.
"""

from pathlib import Path

from whitted.images.exr import encode_exr
from whitted.images.png import write_png

import numpy as np

TEXTURES = Path(__file__).resolve().parent.parent / "scenes" / "textures"


def floor(size: int = 128, tiles: int = 4) -> np.ndarray:
    y, x = np.mgrid[0:size, 0:size] / size * tiles
    tile = (np.floor(x) + 2 * np.floor(y)) % 3
    palette = np.array([[0.78, 0.60, 0.42], [0.66, 0.48, 0.33], [0.85, 0.72, 0.55]])
    rgb = palette[tile.astype(int)]
    grout = (np.minimum(x % 1, 1 - x % 1) < 0.04) | (np.minimum(y % 1, 1 - y % 1) < 0.04)
    rgb[grout] = [0.25, 0.22, 0.2]
    return rgb


def globe(size: int = 256) -> np.ndarray:
    v, u = (np.mgrid[0:size, 0:size] + 0.5) / size
    rgb = np.empty((size, size, 3))
    ocean = np.array([0.1, 0.3, 0.75])
    land = np.array([0.2, 0.6, 0.2])
    continents = (np.sin(9 * u + 2 * np.sin(5 * v)) * np.cos(7 * v + 1.5 * np.sin(4 * u))) > 0.25
    rgb[:] = ocean
    rgb[continents] = land
    rgb[v < 0.12] = [0.95, 0.95, 0.95]  # white north cap at the top of the image
    rgb[v > 0.9] = [0.55, 0.35, 0.2]  # brown south band
    grid = (np.minimum((u * 8) % 1, 1 - (u * 8) % 1) < 0.03) | (np.minimum((v * 8) % 1, 1 - (v * 8) % 1) < 0.03)
    rgb[grid] = [0.9, 0.8, 0.1]
    return rgb


def sky(sun_elevation_deg: float, width: int = 256, height: int = 128) -> np.ndarray:
    """Linear radiance of a latitude-longitude map (Mitsuba's envmap layout: +y up, the image's
    top row the zenith), with a small sun of radiance 2000 at ``sun_elevation_deg``."""
    rows, columns = np.mgrid[0:height, 0:width] + 0.5
    v, u = rows / height, columns / width
    elevation = (0.5 - v) * np.pi  # +pi/2 at the top row
    azimuth = u * 2 * np.pi
    up = np.clip(np.sin(elevation), 0, 1)[..., None]
    horizon_glow = np.exp(-np.abs(elevation) * 6)[..., None]
    rgb = np.where(
        elevation[..., None] > 0,
        (1 - up) * np.array([0.9, 0.95, 1.0]) + up * np.array([0.25, 0.45, 0.9]),
        np.array([0.25, 0.2, 0.15]),
    )
    rgb = rgb + 0.6 * horizon_glow
    sun = np.radians(sun_elevation_deg), np.pi * 0.75  # elevation, azimuth
    direction = np.stack(
        [np.cos(elevation) * np.cos(azimuth), np.sin(elevation), np.cos(elevation) * np.sin(azimuth)], axis=-1
    )
    towards_sun = np.array([np.cos(sun[0]) * np.cos(sun[1]), np.sin(sun[0]), np.cos(sun[0]) * np.sin(sun[1])])
    rgb[direction @ towards_sun > np.cos(np.radians(3.0))] = [2000.0, 1900.0, 1700.0]
    return rgb.astype(np.float32)


def bumps(size: int = 128) -> np.ndarray:
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size * 2 * np.pi
    height = 0.5 + 0.25 * (np.sin(3 * x) * np.sin(2 * y) + 0.5 * np.sin(7 * x + 5 * y))
    return np.clip(height, 0, 1)


def main() -> None:
    TEXTURES.mkdir(parents=True, exist_ok=True)
    for name, rgb in (("floor.png", floor()), ("globe.png", globe())):
        # The colours above are sRGB-encoded values: write them as 8-bit as they are.
        write_png(TEXTURES / name, np.round(np.clip(rgb, 0, 1) * 255).astype(np.uint8))
        print(f"wrote {TEXTURES / name}")
    grey = np.round(bumps() * 255).astype(np.uint8)
    write_png(TEXTURES / "bumps.png", np.repeat(grey[..., None], 3, axis=-1))
    print(f"wrote {TEXTURES / 'bumps.png'}")
    for name, elevation in (("sky.exr", 30.0), ("sun_horizon.exr", 0.0)):
        encode_exr(TEXTURES / name, sky(elevation))
        print(f"wrote {TEXTURES / name}")


if __name__ == "__main__":
    main()

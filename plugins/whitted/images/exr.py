"""EXR files (OpenEXR): a render's linear float32 channels, every one under its own name, and what
made it as header attributes; reading them back, a damaged file in one line."""

from __future__ import annotations

import os
import sys

import numpy as np

from ..errors import WhittedError

RGB = ("R", "G", "B")


def default_channels(image: np.ndarray) -> tuple[str, ...]:
    """The names of an image's channels when none are given: RGB, or RGBA."""
    count = np.shape(image)[-1] if np.ndim(image) == 3 else 0
    if count not in (3, 4):
        raise WhittedError(
            f"an image of shape {np.shape(image)} needs its channels named "
            f"(only 3, RGB, or 4, RGBA, are named by default)"
        )
    return ("R", "G", "B", "A")[:count]


def exr_channels(pixels: np.ndarray, channels) -> dict:
    """OpenEXR's channel dict of an (H, W, C) float32 image: RGB or RGBA in one packed array
    (no copy), any other set one plane a channel, under its own name."""
    channels = tuple(channels)
    if channels in (RGB, RGB + ("A",)):
        return {"".join(channels): pixels}
    if len(set(channels)) != len(channels):
        raise WhittedError(f"an image's channels must have different names, got {', '.join(channels)}")
    return {name: np.ascontiguousarray(pixels[..., k]) for k, name in enumerate(channels)}


def encode_exr(path: str | os.PathLike, rgb: np.ndarray, metadata: dict[str, str] | None = None, channels=None) -> None:
    """Write a linear image (H, W, C) as a float32 EXR file (ZIP, lossless), ``channels`` its
    channels' names (default RGB or RGBA), ``metadata`` as string header attributes. The encoder
    may compress its blocks on every core the process may use (ZIP is most of a render's file
    time: docs/performance.md has the figures)."""
    import OpenEXR

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if OpenEXR.global_thread_count() < cores:
        OpenEXR.set_global_thread_count(cores)
    pixels = np.ascontiguousarray(rgb, dtype=np.float32)
    names = tuple(channels) if channels is not None else default_channels(pixels)
    if pixels.ndim != 3 or pixels.shape[2] != len(names):
        raise WhittedError(f"an image of shape {pixels.shape} cannot have the {len(names)} channels {', '.join(names)}")
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    header.update({key: str(value) for key, value in (metadata or {}).items()})
    with OpenEXR.File(header, exr_channels(pixels, names)) as exr:
        exr.write(str(path))


class c_output_captured:
    """Whatever C code prints on the process's stdout and stderr inside the block goes to a
    file instead (OpenEXR reports a damaged file there, several lines, before it raises);
    ``lines`` holds it afterwards. Python's own streams are flushed first and print as usual
    after."""

    def __init__(self):
        self.lines: list[str] = []

    def __enter__(self):
        import tempfile

        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (AttributeError, OSError, ValueError):
                pass
        self.file = tempfile.TemporaryFile(mode="w+b")
        self.saved = []
        for fd in (1, 2):
            try:
                self.saved.append((fd, os.dup(fd)))
                os.dup2(self.file.fileno(), fd)
            except OSError:  # no such descriptor (a daemon without stdout): nothing to capture
                pass
        return self

    def __exit__(self, *exc_info):
        for fd, saved in self.saved:
            os.dup2(saved, fd)
            os.close(saved)
        self.file.seek(0)
        text = self.file.read().decode("utf-8", "replace")
        self.file.close()
        self.lines = [line.strip() for line in text.splitlines() if line.strip()]
        return False


def _exr_problem(path, exc: Exception, said: list[str]) -> str:
    """The one line for an EXR file OpenEXR cannot read: its own words, the file name dropped."""
    prefix = f"{path}: "
    details = [line.removeprefix(prefix) for line in said if "Warning:" not in line]
    reason = details[-1] if details else " ".join(str(exc).split())
    return f"{path}: not a readable EXR file ({reason})"


def read_exr_header(path: str | os.PathLike) -> dict:
    """The header attributes of an EXR file."""
    import OpenEXR

    try:
        with c_output_captured() as said, OpenEXR.File(str(path), header_only=True) as exr:
            return dict(exr.header())
    except Exception as exc:
        raise WhittedError(_exr_problem(path, exc, said.lines)) from None


def read_exr(path: str | os.PathLike) -> np.ndarray:
    """Read the RGB channels of an EXR file as an (H, W, 3) float32 array. What OpenEXR says of
    a damaged file becomes the one line of the `WhittedError`, not noise on stdout and stderr."""
    import OpenEXR

    path_text = str(path)
    if os.path.isdir(path_text):
        raise WhittedError(f"{path}: is a folder, not an EXR file")
    said = c_output_captured()
    try:
        with said:
            with OpenEXR.File(path_text) as exr:
                channels = exr.channels()
                if "RGB" in channels:
                    pixels = np.array(channels["RGB"].pixels, dtype=np.float32)
                elif "RGBA" in channels:
                    pixels = np.array(channels["RGBA"].pixels[..., :3], dtype=np.float32)
                else:
                    pixels = None
    except Exception as exc:
        raise WhittedError(_exr_problem(path, exc, said.lines)) from None
    if pixels is None:
        raise WhittedError(f"{path}: EXR file has no RGB channels")
    if any("EXR_ERR" in line or "reading pixel data" in line for line in said.lines):
        # read, yet OpenEXR reported damage: its pixels cannot be trusted
        raise WhittedError(_exr_problem(path, RuntimeError("damaged"), said.lines))
    return pixels

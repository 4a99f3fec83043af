"""How much memory a render needs, and refusing one that cannot fit before it starts."""

from __future__ import annotations

import os

from ..errors import WhittedError
from .strips import STRIP_RAYS

MAX_SAMPLES = 1 << 31  # camera rays of one render: Dr.Jit indexes arrays with 32-bit integers
RAY_BYTES = 100  # bytes one camera ray of a strip holds at most while it is traced (measured ~40)
IMAGE_BYTES = 24  # bytes a pixel holds: float32 RGB, the PNG's 8 bits, and the EXR encoder's
BASE_BYTES = 600 << 20  # Python, Mitsuba, Dr.Jit and the scene, before the first render


def available_memory() -> int | None:
    """Bytes of memory the machine can still give (Linux' MemAvailable), or None where unknown.

    WHITTED_FAKE_AVAILABLE_MEMORY (bytes) pretends the machine has that much: it exists so that
    the refusal can be tested on a machine with plenty."""
    fake = os.environ.get("WHITTED_FAKE_AVAILABLE_MEMORY")
    if fake:
        return int(fake)
    try:
        with open("/proc/meminfo") as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def memory_needed(width: int, height: int, spp: int) -> int:
    """About the most memory a render of this size holds at once: the image and its files,
    one strip's rays, and what the process holds before it renders."""
    strip = min(width * height * spp, max(STRIP_RAYS, width * spp))
    return width * height * IMAGE_BYTES + strip * RAY_BYTES + BASE_BYTES


def check_memory(scene_path, width: int, height: int, spp: int) -> None:
    """Refuse, before rendering, a render that cannot fit in the machine's memory."""
    needed, available = memory_needed(width, height, spp), available_memory()
    if available is not None and needed > available:
        raise WhittedError(
            f"{scene_path}: {width}x{height} pixels at {spp} spp needs about "
            f"{needed / 2**30:.1f} GB of memory, and {available / 2**30:.1f} GB are "
            f"available: render it smaller, or with fewer samples"
        )

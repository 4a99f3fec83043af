"""What a render reports: `RenderStats` and the statistics line that ends every render.

The line reads, as POV-Ray's does::

    512x512, 4 spp, llvm_ad_rgb: load 0.03 s, compile 0.41 s, render 1.20 s;
    rays: camera 1048576, shadow 812345, reflected 120034 (1.64 Mrays/s)

Other integrators count no rays for us: their line names the integrator and gives the camera
rays only (which the film and sampler fix), e.g. ``rays: camera 1048576; path counts no others
(8.10 M camera rays/s)``. The same figures go into the EXR file's header (`RenderStats.metadata`).
"""

from __future__ import annotations

import math
import platform
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import whitted

from ..raykinds import RayKind


@dataclass
class RenderStats:
    width: int
    height: int
    spp: int
    engine: str  # "llvm_ad_rgb", "scalar_rgb", "cuda_ad_rgb" or "reference"
    load_s: float
    compile_s: float
    render_s: float  # wall time of the render call (compilation included)
    rays: dict = field(default_factory=dict)
    integrator: str = "whitted"  # the XML name of the integrator that rendered it
    described: str = ""  # the integrator as it describes itself (its parameters)
    refined_pixels: int | None = None  # adaptive: pixels given n x n rays (spp is then that n x n)
    threshold: float | None = None  # adaptive or corners: the threshold
    recurse: float | None = None  # adaptive's second level: its threshold ...
    split_subcells: int = 0  # ... and the sub-cells it split into 2 x 2
    corners: int | None = None  # Whitted's corner scheme: its levels ...
    split_cells: int | None = None  # ... and the cells it split, over all levels
    for_texture: int = 0  # pixels the footprint rule refined or split alone
    channels: tuple = ("R", "G", "B")  # the image's channels, as Mitsuba names them
    light_scale: float | None = None  # --physical-light: the factor of the point lights

    def sampling(self) -> str:
        texture = f", {self.for_texture} for texture" if self.for_texture else ""
        if self.corners is not None:
            return (
                f"Whitted's corners, {self.corners} levels above {self.threshold:g}: split "
                f"{self.split_cells} cells{texture}"
            )
        if self.refined_pixels is None:
            return f"{self.spp} spp"
        side = math.isqrt(self.spp)
        share = 100.0 * self.refined_pixels / max(1, self.width * self.height)
        second = (
            f", split {self.split_subcells} sub-cells above {self.recurse:g} into 2x2"
            if self.recurse is not None
            else ""
        )
        return (
            f"adaptive {side}x{side} above {self.threshold:g}: refined {self.refined_pixels} of "
            f"{self.width * self.height} pixels ({share:.1f} %){texture}{second}"
        )

    def line(self) -> str:
        total = sum(self.rays.values())
        speed = total / self.render_s / 1e6 if self.render_s > 0 else 0.0
        if self.integrator == "whitted":
            shown = [kind for kind in RayKind if self.rays.get(kind.key, 0) or kind in (RayKind.CAMERA, RayKind.SHADOW)]
            rays = ", ".join(f"{kind.label} {self.rays.get(kind.key, 0)}" for kind in shown)
            rays += f" ({speed:.2f} Mrays/s)"
        else:  # a stock integrator: only the camera rays are known
            rays = (
                f"camera {self.rays.get('camera', 0)}; {self.integrator} counts no others ({speed:.2f} M camera rays/s)"
            )
        light = f", point lights x {self.light_scale:.4g}" if self.light_scale is not None else ""
        return (
            f"{self.width}x{self.height}, {self.sampling()}, {self.engine}{light}: load "
            f"{self.load_s:.2f} s, compile {self.compile_s:.2f} s, render {self.render_s:.2f} s; "
            f"rays: {rays}"
        )

    def metadata(self, scene_path) -> dict[str, str]:
        """What made the image, as an EXR file's header attributes (as renderers write them)."""

        def installed(name: str) -> str:
            try:
                return version(name)
            except PackageNotFoundError:
                return "unknown"

        return {
            "software": f"whitted-mitsuba {whitted.__version__}",
            "whitted:scene": str(Path(scene_path).resolve()),
            "whitted:integrator": self.integrator,
            "whitted:integrator_parameters": " ".join(self.described.split()),
            "whitted:sampling": self.sampling(),
            "whitted:spp": str(self.spp),
            "whitted:variant": self.engine,
            "whitted:versions": (
                f"mitsuba {installed('mitsuba')}, drjit {installed('drjit')}, python {platform.python_version()}"
            ),
            "whitted:render_seconds": f"{self.render_s:.3f}",
            "whitted:rays": ", ".join(f"{kind} {count}" for kind, count in self.rays.items()),
            **(
                {"whitted:light_scale": f"{self.light_scale:.6g} (--physical-light: the point lights times pi d0^2)"}
                if self.light_scale is not None
                else {}
            ),
        }

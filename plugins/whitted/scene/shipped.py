"""The scenes that ship with the package: the stages, the brief, the hard cases, Mitsuba's scenes.

They live in the project's scenes/ folder and are installed with the package as ``whitted.shipped_scenes``
(pyproject.toml maps the one onto the other), so that an installed ``whitted`` finds them from
any directory: ``whitted stages`` renders the shipped stages, and ``whitted render brief`` (or
``brief.xml``, ``stages/04_shadows``, ``04_shadows``, ``mitsuba/cornell_box``) a shipped scene by
its name, where no file of that name is found first. A file a scene names (a texture) that is
not found beside the scene is looked for in the shipped scenes' folders last (`search_folders`),
so that a copy of a shipped scene renders anywhere. Neither Mitsuba nor numpy is imported.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path


def folder() -> Path:
    """The folder of the shipped scenes (the source tree's scenes/, or the installed copy)."""
    return Path(str(resources.files("whitted.shipped_scenes")))


def stages() -> Path:
    """The folder of the feature stages' scenes."""
    return folder() / "stages"


@lru_cache(maxsize=1)
def search_folders() -> tuple[Path, ...]:
    """The last places where a relative file name of a scene (a texture) is looked for: the shipped
    scenes' folder, then each of its folders that holds a scene. A copy of a shipped scene made
    anywhere thus finds the shipped textures by the name it gives them: ``textures/floor.png``
    (brief.xml) in the scenes' folder, ``../textures/floor.png`` (a stage) from scenes/stages/."""
    root = folder()
    inner = sorted({path.parent for path in root.rglob("*.xml")} - {root})
    return (root, *inner)


def names() -> list[str]:
    """Every shipped scene, as its path under the scenes folder without .xml ('stages/04_shadows')."""
    root = folder()
    return sorted(str(path.relative_to(root).with_suffix("")) for path in root.rglob("*.xml"))


def find(name: str) -> Path | None:
    """The shipped scene ``name`` names: its path under the scenes folder, with or without .xml
    ('brief', 'stages/04_shadows.xml'), or its file name alone where that is unique ('04_shadows');
    None where none does."""
    wanted = str(name).removesuffix(".xml").strip("/")
    if not wanted:
        return None
    known = names()
    if wanted in known:
        return folder() / f"{wanted}.xml"
    by_stem = [entry for entry in known if entry.rsplit("/", 1)[-1] == wanted]
    return folder() / f"{by_stem[0]}.xml" if len(by_stem) == 1 else None


def resolve(scene: str) -> Path:
    """``scene`` as given where such a file exists, else the shipped scene it names, else as given
    (so that the reader's 'not found' names what the user wrote)."""
    path = Path(scene)
    if path.exists():
        return path
    return find(scene) or path

"""A scene file as written: its XML tree (includes in place), its ``<default>`` parameters and their
``$name`` uses.

Both engines start here, each parsing the file once: the Mitsuba side (`whitted.render.loading`) checks
what Mitsuba would take silently and then hands the file to Mitsuba's own loader; the reference
(`whitted.reference.reader`) reads its plain dataclasses from the same tree. So both read a scene
the same way, as Mitsuba 3.9's loader does:

- ``<include filename="..."/>`` (anywhere) is replaced by the included file: the children of its
  ``<scene>`` root, or its one root element (named after the include's ``name``). A relative name
  is looked for in the including file's folder, then in the folders of the files that included
  that one, then in the scene's own folder and the current one (Mitsuba's file resolver, to which
  each include prepends its file's folder); includes nest at most 15 deep.
- a ``<path value="..."/>`` at the top adds its folder to the search of what follows, and of the
  scene's textures (`SceneFile.resolve`: a texture's relative name is looked for in those folders,
  the scene's own folder and the current one, in that order, and last in the shipped scenes'
  folders, `whitted.scene.shipped.search_folders`, which the Mitsuba side appends to Mitsuba's
  file resolver: so a copy of a shipped scene finds the shipped textures from anywhere).
- ``<default name="spp" value="4"/>`` declares a parameter the scene uses as ``$spp``; when a name
  is declared twice, the first declaration counts. An override (``--spp 16``, ``-D spp=16``)
  replaces the declared value; one that the scene does not declare, or declares but uses nowhere
  (Mitsuba's "unused parameter"), is an error, never silently ignored.

Neither Mitsuba nor numpy is imported.
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import WhittedError
from . import shipped

SCENE_VERSION = "3.0.0"
PARAMETER = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")  # $name, as Mitsuba's loader reads it
MAX_INCLUDE_DEPTH = 15  # Mitsuba's ParserConfig.max_include_depth


@dataclass
class SceneFile:
    path: Path
    root: ElementTree.Element  # <scene>, every <include> replaced by what it includes
    defaults: dict[str, str]  # the top-level <default> parameters, name -> value
    used: set[str] = field(default_factory=set)  # the names used as $name anywhere
    origins: dict = field(default_factory=dict)  # element -> the included file it comes from
    search: list[Path] = field(default_factory=list)  # the <path> folders, the latest first

    def values(self, overrides: dict[str, object] | None = None) -> dict[str, str]:
        """The defaults with ``overrides`` applied, each override checked against the declared
        defaults and their uses (as strings, the way Mitsuba takes them)."""
        values = dict(self.defaults)
        for name, value in (overrides or {}).items():
            if name not in self.defaults:
                raise WhittedError(
                    f'{self.path}: the scene has no <default name="{name}"> to override '
                    f"(declare it and use ${name} where it belongs)"
                )
            if name not in self.used:
                raise WhittedError(
                    f'{self.path}: <default name="{name}"> is used nowhere (no '
                    f"${name} in the scene), so setting it to '{value}' would change "
                    f"nothing (use ${name} where it belongs)"
                )
            values[name] = str(value)
        return values

    def overrides(self, overrides: dict[str, object] | None) -> dict[str, str]:
        """Only the ``overrides`` (checked, as strings): what Mitsuba's loader is given."""
        values = self.values(overrides)
        return {name: values[name] for name in (overrides or {})}

    def file_of(self, node) -> Path:
        """The file an element was written in (the scene, or a file it includes)."""
        return self.origins.get(node, self.path)

    def folders(self) -> list[Path]:
        """Where a relative name of a file the scene names is looked for, in order: the <path>
        folders, the scene's folder and the current one (as Mitsuba's file resolver), then the
        shipped scenes' folders (`whitted.scene.shipped.search_folders`)."""
        return [*self.search, self.path.parent, Path.cwd(), *shipped.search_folders()]

    def resolve(self, filename: str) -> Path:
        """A file the scene names (a texture), found as Mitsuba's file resolver finds it: an
        absolute name as it is; a relative one in `folders`, the first where it exists (else the
        name as it is, relative to the current folder, where it will not be found)."""
        return resolve(filename, self.folders())

    def looked_in(self) -> str:
        """The folders `resolve` searches, for a message: 'looked in A, B, C'."""
        return "looked in " + ", ".join(dict.fromkeys(str(folder.resolve()) for folder in self.folders()))


def resolve(filename: str, folders: list[Path]) -> Path:
    """``filename`` in the first of ``folders`` where it exists (Mitsuba's FileResolver.resolve)."""
    path = Path(filename)
    if path.is_absolute():
        return path
    for folder in folders:
        if (folder / path).exists():
            return folder / path
    return path


def _parse(path: Path, included_by: Path | None = None) -> ElementTree.Element:
    """The root element of one XML file, or one line saying why not."""
    by = f" (included by {included_by})" if included_by is not None else ""
    if path.is_dir():
        raise WhittedError(f"{path}: is a folder, not a scene file{by}")
    if not path.is_file():
        raise WhittedError(f"{path}: scene file not found{by}")
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError as exc:
        raise WhittedError(f"{path}: not a valid XML file ({exc}){by}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise WhittedError(f"{path}: cannot be read ({exc}){by}") from None
    version = root.get("version")
    if version is None:
        what = "<scene>" if root.tag == "scene" else f"the root element <{root.tag}>"
        raise WhittedError(f'{path}: {what} has no version attribute (use version="{SCENE_VERSION}"){by}')
    if not re.fullmatch(r"[23]\.\d+\.\d+", version):
        raise WhittedError(f"{path}: scene version '{version}' is not supported (use {SCENE_VERSION}){by}")
    return root


class _Includes:
    """Replaces every <include> of a tree by what it includes, as Mitsuba's parser does."""

    def __init__(self, main: Path, defaults: dict[str, str]):
        self.main, self.defaults = main, defaults
        self.origins: dict = {}
        self.search: list[Path] = []  # <path> folders, the latest first

    def expand(self, element, file: Path, chain: list[Path], depth: int = 0) -> None:
        """Expand the includes under ``element`` (written in ``file``; ``chain``: the folders of
        the files that included it, the nearest first)."""
        index = 0
        while index < len(element):
            child = element[index]
            if child.tag == "path" and depth == 0 and element.tag == "scene":
                self.search.insert(0, self.folder(child, file))
            if child.tag != "include":
                self.expand(child, file, chain, depth)
                index += 1
                continue
            nodes = self.included(child, file, chain, depth)
            element[index : index + 1] = nodes
            index += len(nodes)

    def included(self, include, file: Path, chain: list[Path], depth: int) -> list:
        """The elements an <include> stands for, their own includes expanded."""
        name = include.get("filename")
        where = f'{file}: <include filename="{name}">'
        if not name:
            raise WhittedError(f"{file}: <include> needs a filename attribute")
        if depth + 1 >= MAX_INCLUDE_DEPTH:
            raise WhittedError(
                f"{where}: includes nest more than {MAX_INCLUDE_DEPTH} deep (does a file include itself?)"
            )
        text = substitute(name, self.defaults)
        folders = [file.parent, *chain, *self.search, self.main.parent, Path.cwd()]
        target = resolve(text, folders)
        if not target.exists():
            looked = ", ".join(dict.fromkeys(str(folder.resolve()) for folder in folders))
            raise WhittedError(f"{where}: the included file was not found (looked in {looked})")
        if target.is_dir():
            raise WhittedError(f"{where}: {target} is a folder, not a scene file")
        included = _parse(target, included_by=file)
        if included.tag != "scene" and include.get("name") is not None:
            included.set("name", include.get("name"))
        holder = ElementTree.Element("holder")
        holder.extend(list(included) if included.tag == "scene" else [included])
        self.expand(holder, target, [file.parent, *chain], depth + 1)
        nodes = list(holder)
        for node in nodes:
            for inner in node.iter():
                self.origins.setdefault(inner, target)
        return nodes

    def folder(self, node, file: Path) -> Path:
        """A <path value="..."/>'s folder: beside the file first, else as the resolver finds it."""
        value = substitute(node.get("value") or "", self.defaults)
        folder = Path(value)
        if not folder.is_absolute():
            beside = file.parent / folder
            folder = beside if beside.exists() else resolve(value, [*self.search, self.main.parent, Path.cwd()])
        if not folder.is_dir():
            raise WhittedError(f"{file}: <path value=\"{node.get('value')}\">: folder '{folder}' not found")
        return folder


def read(path: str | os.PathLike) -> SceneFile:
    """Parse ``path``: a Mitsuba 3 <scene> with a version, its includes in place, and well-formed
    <default>s."""
    path = Path(path)
    root = _parse(path)
    if root.tag != "scene":
        raise WhittedError(f"{path}: the root element is <{root.tag}>, not <scene>")
    declared: dict[str, str] = {}
    for node in root:  # the main file's own defaults, for $names in include filenames
        if node.tag == "default" and node.get("name") and node.get("value") is not None:
            declared.setdefault(node.get("name", ""), node.get("value", ""))
    includes = _Includes(path, declared)
    includes.expand(root, path, [])
    defaults: dict[str, str] = {}
    top = set(root)
    used = set()
    for node in root.iter():
        if node.tag == "default":
            name, value = node.get("name"), node.get("value")
            where = includes.origins.get(node, path)
            if not name or value is None:
                raise WhittedError(f'{where}: <default name="{name}"> needs both a name and a value')
            if node not in top:
                raise WhittedError(f'{where}: <default name="{name}"> must be at the top level of <scene>')
            defaults.setdefault(name, value)  # the first declaration counts, as in Mitsuba
            continue
        for text in node.attrib.values():
            used.update(PARAMETER.findall(text))
    return SceneFile(path, root, defaults, used, includes.origins, includes.search)


def substitute(text: str, values: dict[str, str], missing=None) -> str:
    """``text`` with every ``$name`` replaced by ``values[name]``. A name without a value is left
    as it is, or passed to ``missing(name)`` (which returns the replacement or raises)."""

    def replace(match):
        name = match.group(1)
        if name in values:
            return values[name]
        return match.group(0) if missing is None else missing(name)

    return PARAMETER.sub(replace, text)

"""Where the robot models bundled with gait live, and how ``Robot.load`` resolves a name."""
from __future__ import annotations

import atexit
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Dict, List, Optional, Union

from . import _gait

PathLike = Union[str, "os.PathLike[str]"]


def models_dir() -> Path:
    """The directory of the bundled models (``gait/models`` in the installed package).

    In a source checkout ``python/gait/models`` is a symbolic link to the repository's
    ``models/`` directory; the wheel carries real copies of the URDF and TOML files.
    """
    return (Path(__file__).parent / "models").resolve()


def toml_names(directory: Path) -> List[str]:
    """Stems of the TOML files in ``directory`` (none if it does not exist), sorted."""
    if not directory.is_dir():
        return []
    return sorted(p.stem for p in directory.glob("*.toml"))


def bundled_models() -> List[str]:
    """Names of the bundled models, for ``Robot.load(name)``."""
    return toml_names(models_dir())


def bare_name(path: PathLike, expects: str) -> "str | None":
    """``path`` as text if it is a bare name (no directory separator, no suffix), which names a
    bundled file, else ``None``. ``expects`` completes the ParameterError for a non-path,
    e.g. ``"Robot.load expects a path (str or os.PathLike) or a bundled model name"``."""
    try:
        text = os.fsdecode(os.fspath(path))
    except TypeError:
        raise _gait.ParameterError(f"{expects}, got {type(path).__name__}") from None
    if text and "/" not in text and os.sep not in text and Path(text).suffix == "":
        return text
    return None


def resolve_description(path: PathLike) -> Path:
    """The description file ``Robot.load(path)`` reads.

    A bare name (no directory separator, no suffix), such as ``"gaitbot"``, names a bundled
    model; anything else is a path to a description TOML, used as given.
    """
    text = bare_name(
        path, "Robot.load expects a path (str or os.PathLike) or a bundled model name"
    )
    if text is None:
        return Path(os.fsdecode(os.fspath(path)))
    # Looked up among the bundled names rather than as a path: a name the file system
    # refuses (too long, say) is simply not bundled.
    candidate = models_dir() / f"{text}.toml"
    if text in EXTERNAL_URDFS and text in bundled_models():
        return external_description(text, candidate)
    if text not in bundled_models():
        known = ", ".join(bundled_models()) or "none found"
        raise _gait.ModelNotFoundError(
            f"no bundled model named '{text}' (bundled: {known}); "
            f"to load a file, pass its path, e.g. './{text}.toml'"
        )
    return candidate


class ExternalUrdf:
    """A bundled description whose URDF another package installs: ``package`` (the PyPI
    name, e.g. ``example-robot-data``) and the tail of the file's path among the package's
    installed files (``talos_data/robots/talos_reduced.urdf``)."""

    def __init__(self, package: str, tail: str) -> None:
        self.package = package
        self.tail = tail


#: Bundled descriptions without a URDF of their own, by model name.
EXTERNAL_URDFS: Dict[str, ExternalUrdf] = {
    "talos": ExternalUrdf("example-robot-data", "talos_data/robots/talos_reduced.urdf"),
}


def find_installed_file(package: str, tail: str) -> Optional[Path]:
    """The file of the installed distribution ``package`` whose path ends with ``tail``
    (looked up in the distribution's record through importlib.metadata, so that the
    cmeel prefix or wherever the package puts it is not assumed), or ``None``."""
    from importlib import metadata

    try:
        dist = metadata.distribution(package)
    except metadata.PackageNotFoundError:
        return None
    for entry in dist.files or []:
        if entry.as_posix().endswith("/" + tail):
            path = Path(str(dist.locate_file(entry)))
            if path.is_file():
                return path
    return None


_written: Dict[str, Path] = {}
_scratch: List[Path] = []


def _scratch_dir() -> Path:
    """A directory of this process for the descriptions external_description writes,
    removed at exit."""
    if not _scratch:
        directory = Path(tempfile.mkdtemp(prefix="gait-models-"))
        atexit.register(shutil.rmtree, directory, True)
        _scratch.append(directory)
    return _scratch[0]


def external_description(name: str, bundled: Path) -> Path:
    """The description ``Robot.load(name)`` reads for a model of EXTERNAL_URDFS: the
    bundled TOML with its ``urdf`` key set to the installed package's file (written once per
    process into a temporary directory, since the package's location is known only at run
    time). Raises ModelNotFoundError saying what to install when the package is missing."""
    spec = EXTERNAL_URDFS[name]
    urdf = find_installed_file(spec.package, spec.tail)
    if urdf is None:
        raise _gait.ModelNotFoundError(
            f"bundled model '{name}' needs the URDF of the Python package {spec.package} "
            f"({spec.tail}), which is not installed: pip install {spec.package}"
        )
    path = _written.get(name)
    if path is None or not path.is_file():
        # A top-level key must precede the first [table]; JSON's string escapes are valid in
        # a TOML basic string.
        text = f"urdf = {json.dumps(str(urdf))}\n" + bundled.read_text(encoding="utf-8")
        path = _scratch_dir() / f"{name}.toml"
        path.write_text(text, encoding="utf-8")
        _written[name] = path
    return path

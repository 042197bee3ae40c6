"""interact: place a posed SMPL-family human in a 3D scene from a sentence."""

import sys
from importlib import import_module
from pathlib import Path

__version__ = "0.1.0"

# The built-in scenes and presets, shipped in the wheel; in a checkout these are links to the
# repository's top-level scenes/ and configs/.
BUILTIN = Path(__file__).resolve().parent / "builtin"
SCENES_DIR = BUILTIN / "scenes"
CONFIG_DIR = BUILTIN / "configs"

from interact import open3d_import  # noqa: E402

open3d_import.install()


def lazy_exports(package: str, exports: dict[str, str]):
    """A package's `__getattr__` (PEP 562) that imports an exported name's module on first use, so
    importing the package stays light: `exports` maps each public name to the module defining it."""

    def __getattr__(name):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(exports[name]), name)
        setattr(sys.modules[package], name, value)
        return value

    return __getattr__

"""interact: place a posed SMPL-family human in a 3D scene from a sentence."""

from pathlib import Path

__version__ = "0.1.0"

# The built-in scenes and presets, shipped in the wheel; in a checkout these are links to the
# repository's top-level scenes/ and configs/.
BUILTIN = Path(__file__).resolve().parent / "builtin"
SCENES_DIR = BUILTIN / "scenes"
CONFIG_DIR = BUILTIN / "configs"

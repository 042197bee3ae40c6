"""Open3D without its web drawing at import time.

`import open3d` also imports `open3d.visualization.draw_plotly`, which pulls in Plotly and Dash
(about 0.4 s, the larger part of Open3D's import) although nothing here draws with them. While
`install()` is in effect, that module is a stand-in whose functions import the real one the first
time one of them is called, so `open3d.visualization.draw_plotly(...)` still works for anyone
who uses it.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import types

MODULE = "open3d.visualization.draw_plotly"
NAMES = ("get_plotly_fig", "draw_plotly", "draw_plotly_server")


class _Finder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Answers the first import of MODULE with the stand-in; later imports find the real module."""

    def __init__(self):
        self.real = False

    def find_spec(self, name, path=None, target=None):
        if name != MODULE or self.real:
            return None
        return importlib.machinery.ModuleSpec(name, self)

    def create_module(self, spec):
        module = types.ModuleType(spec.name, "stand-in for Open3D's Plotly drawing, loaded on first call")
        for name in NAMES:
            setattr(module, name, self._deferred(name))
        return module

    def exec_module(self, module):
        pass

    def _deferred(self, name):
        def call(*args, **kwargs):
            return getattr(self.load(), name)(*args, **kwargs)

        call.__name__ = name
        return call

    def load(self) -> types.ModuleType:
        """The real module, imported once, and bound where the stand-in's functions were."""
        module = sys.modules.get(MODULE)
        if not self.real:
            self.real = True
            sys.modules.pop(MODULE, None)
            module = importlib.import_module(MODULE)
            visualization = sys.modules.get("open3d.visualization")
            for name in NAMES:
                if visualization is not None and hasattr(module, name):
                    setattr(visualization, name, getattr(module, name))
        return module


_FINDER = _Finder()


def install() -> None:
    """Defer the Plotly drawing for an `open3d` not yet imported (no effect once it is)."""
    if "open3d" not in sys.modules and _FINDER not in sys.meta_path:
        sys.meta_path.insert(0, _FINDER)

"""Offscreen rendering and the interactive viewer.

`render_views(meshes, out_path, views=("front", "side"))` writes a PNG of named views side by side.
`Viewer(interact.result.read_result(folder)).run()` opens the interactive window (`interact view`; keys in `KEYS`).
"""

from interact.viz.render import VIEWS, render_views
from interact.viz.viewer import KEYS, Viewer

__all__ = ["KEYS", "VIEWS", "Viewer", "render_views"]

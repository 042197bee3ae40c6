"""Open3D's Plotly drawing is deferred, not lost (`interact.open3d_import`)."""

import subprocess
import sys

SCRIPT = """
import sys
import interact
import numpy as np
import open3d
assert "dash" not in sys.modules and "plotly" not in sys.modules, "open3d imported its web drawing"
cloud = open3d.geometry.PointCloud(open3d.utility.Vector3dVector(np.random.rand(20, 3)))
figure = open3d.visualization.get_plotly_fig([cloud])
assert type(figure).__name__ == "Figure", type(figure)
assert "dash" in sys.modules
from open3d.visualization import draw_plotly
print("ok")
"""


def test_plotly_drawing_loads_on_first_call():
    run = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.strip().endswith("ok")

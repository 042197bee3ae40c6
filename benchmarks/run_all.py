"""Run every benchmark in turn (`make bench`)."""

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).parent

for script in ("body.py", "sdf.py", "optimise.py", "physics.py", "mesh_scene.py", "motion.py"):
    print(f"\n=== benchmarks/{script} ===", flush=True)
    subprocess.run([sys.executable, str(HERE / script)], check=True)

"""Scene tests share one private SDF cache and the grids they build (session fixtures)."""


import numpy as np
import pytest

from tests.cache import private_cache  # noqa: F401  (a fresh cache folder for the session)
import trimesh




from tests.scene.analytic import BOX, BOX_C, SPHERE_C, SPHERE_R


@pytest.fixture(scope="session")
def shapes_dir(tmp_path_factory):
    """A folder with box.ply, sphere.ply, two overlapping boxes, an open tube and a spec using them."""
    d = tmp_path_factory.mktemp("shapes")
    trimesh.creation.box(extents=BOX, transform=trimesh.transformations.translation_matrix(BOX_C)).export(d / "box.ply")
    s = trimesh.creation.icosphere(subdivisions=4, radius=SPHERE_R)
    s.apply_translation(SPHERE_C)
    s.export(d / "sphere.ply")
    a = trimesh.creation.box(bounds=[[0, 0, 0], [0.3, 0.3, 0.3]])
    b = trimesh.creation.box(bounds=[[0.15, 0.15, 0.15], [0.45, 0.45, 0.45]])
    trimesh.util.concatenate([a, b]).export(d / "overlap.ply")
    tube = trimesh.creation.cylinder(radius=0.1, height=0.4, sections=24)
    keep = np.abs(tube.face_normals[:, 2]) < 0.5          # drop the caps: an open tube
    trimesh.Trimesh(tube.vertices, tube.faces[keep]).export(d / "tube.ply")
    (d / "shapes.yaml").write_text(
        "name: shapes\n"
        "floor: false\n"
        "objects:\n"
        "  - {name: box, mesh: box.ply}\n"
        "  - {name: sphere, mesh: sphere.ply}\n"
    )
    return d


@pytest.fixture(scope="session")
def shapes(shapes_dir):
    """The box + sphere scene with its grid built once."""
    from interact.scene import Scene

    scene = Scene.load(shapes_dir / "shapes.yaml")
    scene.sdf_grid()
    return scene


@pytest.fixture(scope="session")
def bench():
    from interact.scene import Scene

    scene = Scene.load("bench")
    scene.sdf_grid()
    return scene


def soup(mesh, rng):
    """Every triangle on its own vertices, each with a random orientation."""
    tri = mesh.triangles.copy()
    flip = rng.random(len(tri)) < 0.5
    tri[flip] = tri[flip][:, ::-1]
    return trimesh.Trimesh(tri.reshape(-1, 3), np.arange(len(tri) * 3).reshape(-1, 3), process=False)


@pytest.fixture(scope="session")
def room(tmp_path_factory):
    """kitchen.ply: a one-sided room shell (normals into the room, 5 x 4 x 2.6 m) on a 12 cm floor
    slab, a closed counter (top at 1.02 m) along +Y, and a chair of boxes as a triangle soup
    (backrest at -Y), loaded as a scene."""
    from interact.scene import Scene

    rng = np.random.default_rng(1)
    shell = trimesh.creation.box(extents=[5.0, 4.0, 2.6], transform=trimesh.transformations.translation_matrix(
        [0, 0, 0.12 + 1.3]))
    shell.invert()
    slab = trimesh.creation.box(bounds=[[-2.5, -2.0, 0.0], [2.5, 2.0, 0.12]])
    counter = trimesh.creation.box(bounds=[[-2.4, 1.2, 0.12], [0.6, 1.9, 1.02]])
    seat = trimesh.creation.box(bounds=[[1.0, -1.0, 0.55], [1.45, -0.55, 0.6]])
    back = trimesh.creation.box(bounds=[[1.0, -1.0, 0.6], [1.45, -0.95, 1.05]])
    legs = [trimesh.creation.box(bounds=[[x, y, 0.12], [x + 0.04, y + 0.04, 0.55]])
            for x in (1.0, 1.41) for y in (-1.0, -0.59)]
    chair = soup(trimesh.util.concatenate([seat, back] + legs), rng)
    path = tmp_path_factory.mktemp("room") / "kitchen.ply"
    trimesh.util.concatenate([shell, slab, counter, chair]).export(path)
    return Scene.load(path)

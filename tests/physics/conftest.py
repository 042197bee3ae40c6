"""Physics tests share one body model, a private cache, and bodies placed directly from joint
angles (no optimiser): a pose from the seed postures, turned into the world and lowered until a
named body part rests at a height."""


import numpy as np
import pytest

from tests.cache import private_cache  # noqa: F401  (a fresh cache folder for the session)
import torch
from scipy.spatial.transform import Rotation

from interact.body import BodyModel
from interact.body.prior import seed_pose
from interact.scene import Scene

Y_UP_TO_Z_UP = Rotation.from_euler("x", 90, degrees=True)   # the model's +Y up -> the world's +Z up




@pytest.fixture(scope="session")
def body():
    return BodyModel.default()


@pytest.fixture(scope="session")
def scenes():
    return {name: Scene.load(name) for name in ("bench", "bedroom", "empty_room")}


def vertices_of(model, params) -> np.ndarray:
    with torch.no_grad():
        return model(**{k: torch.as_tensor(v) for k, v in params.items()}).vertices[0].numpy()


def place(model, posture: str, part: str, height: float, xy=(0.0, 0.0), turn=None, lowest_of_body=False) -> dict:
    """smplx-style params of `posture` turned by `turn` (a world Rotation after Y-up -> Z-up), with
    `part`'s centre over `xy` and its lowest vertex (or the whole body's) at `height`."""
    R = (turn or Rotation.identity()) * Y_UP_TO_Z_UP
    params = dict(global_orient=R.as_rotvec()[None].astype(np.float32),
                  body_pose=seed_pose(posture).numpy()[None].astype(np.float32),
                  transl=np.zeros((1, 3), np.float32))
    v = vertices_of(model, params)
    ids = model.parts[part]
    low = v[:, 2].min() if lowest_of_body else v[ids, 2].min()
    centre = v[ids].mean(0)
    params["transl"] = np.array([[xy[0] - centre[0], xy[1] - centre[1], height - low]], np.float32)
    return params


MATTRESS_TOP = 0.52   # bed: frame 0.30 + mattress 0.22
SEAT_TOP = 0.45       # bench


def seated(model, lift: float = 0.002) -> dict:
    """Sitting on the bench (which faces +Y), buttocks `lift` above the seat."""
    return place(model, "sitting", "buttocks", SEAT_TOP + lift, (0.0, -0.02), Rotation.from_euler("z", 180, degrees=True))


def lying(model, lift: float = 0.002) -> dict:
    """Lying on the back on the bed, head toward the headboard (-Y), back `lift` above the mattress."""
    return place(model, "lying", "back", MATTRESS_TOP + lift, (0.0, 0.1),
                 Rotation.from_euler("z", 180, degrees=True) * Rotation.from_euler("x", -90, degrees=True))


def standing(model, lean_deg: float = 0.0) -> dict:
    """Standing on the floor, the whole body leaning forward by `lean_deg` (a rigid tilt)."""
    return place(model, "standing", "soles", 0.001, turn=Rotation.from_euler("x", lean_deg, degrees=True),
                 lowest_of_body=True)


RELATIONS = [{"body_part": "buttocks", "object_part": "bench.seat", "kind": "on", "distance": 0.002, "holds": True}]


def seated_and_above(model) -> dict:
    """Two candidates: 0 seated on the bench, 1 the same pose 20 cm above the seat."""
    a, b = seated(model), seated(model, lift=0.20)
    return {k: np.concatenate([a[k], b[k]]) for k in a}

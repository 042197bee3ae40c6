"""smplx-style parameter dictionaries: read them from files, set one joint, carry a body into the
world frame (+Z up, standing on z = 0)."""

from __future__ import annotations

from pathlib import Path

from interact.errors import InteractError


def numbers(text: str, what: str):
    import numpy as np

    try:
        values = [float(x) for x in text.replace(",", " ").split()]
    except ValueError:
        raise InteractError(f"{what}: {text!r} is not a list of numbers (e.g. 0,0,1.2)") from None
    return np.asarray(values, dtype=np.float32)


def read_params(path: Path, model, index: int = 0) -> dict:
    """smplx-style parameters from .npz/.json/.yaml, as (1, D) float32 arrays; other keys ignored."""
    import numpy as np

    path = Path(path)
    if not path.exists():
        raise InteractError(f"parameters file {path} not found")
    suffix = path.suffix.lower()
    try:
        if suffix == ".npz":
            with np.load(path, allow_pickle=False) as npz:
                raw = {k: npz[k] for k in npz.files}
        elif suffix == ".json":
            import json

            raw = json.loads(path.read_text())
        elif suffix in (".yaml", ".yml"):
            from interact.io import read_yaml

            raw = read_yaml(path, "parameters")
        else:
            raise InteractError(f"{path}: parameters must be .npz, .json or .yaml")
    except (ValueError, OSError) as exc:
        raise InteractError(f"could not read parameters from {path} ({exc})") from None
    if not isinstance(raw, dict):
        raise InteractError(f"{path} must hold a mapping of parameter names to numbers")
    dims = model.param_dims()
    params = {}
    for name, value in raw.items():
        if name not in dims:
            continue
        try:
            arr = np.asarray(value, dtype=np.float32)
        except (TypeError, ValueError):
            raise InteractError(f"{path}: {name} is not numeric") from None
        if arr.ndim >= 2 and arr.shape[0] > 1 and arr.reshape(arr.shape[0], -1).shape[1] in (dims[name], 63, 69):
            if not 0 <= index < arr.shape[0]:
                raise InteractError(f"{path}: index {index} is out of range for {arr.shape[0]} rows", arg="index")
            arr = arr[index]
        params[name] = arr.reshape(1, -1)
    return params


def set_joint_rotation(model, params: dict, spec: str, degrees: bool = False) -> None:
    """Set one joint's axis-angle from 'name=x,y,z' in the smplx-style `params` (in place)."""
    import numpy as np

    if "=" not in spec:
        raise InteractError(f"joint rotation {spec!r}: write JOINT=X,Y,Z, e.g. left_shoulder=0,0,1.2", arg="pose")
    name, values = (s.strip() for s in spec.split("=", 1))
    aa = numbers(values, f"joint rotation {name}")
    if aa.shape != (3,):
        raise InteractError(f"joint rotation {name}: give three numbers (an axis-angle vector), got {len(aa)}",
                            arg="pose")
    if degrees:
        aa = np.radians(aa).astype(np.float32)
    names = list(model.joint_names)
    if name in ("global_orient", "root"):
        name = names[0]
    if name not in names:
        close = [n for n in names if name.split("_")[-1] in n][:6]
        raise InteractError(f"joint rotation: unknown joint {name!r} for a {model.kind} model"
                            + (f"; did you mean {', '.join(close)}?" if close else f"; joints are {', '.join(names)}"),
                            arg="pose")
    joint, start = names.index(name), 0
    dims = model.param_dims()
    for pname, n in model.pose_layout:
        if start <= joint < start + n:
            if pname in ("left_hand_pose", "right_hand_pose") and dims[pname] != 3 * n:
                raise InteractError("a finger joint's rotation needs a model loaded with use_pca=False", arg="pose")
            current = params.get(pname)
            if current is None:
                current = np.zeros((1, 3 * n), dtype=np.float32)
            current = np.array(current, dtype=np.float32).reshape(1, -1)
            current[0, 3 * (joint - start): 3 * (joint - start) + 3] = aa
            params[pname] = current
            return
        start += n
    raise InteractError(f"joint rotation: joint {name!r} has no pose parameter in a {model.kind} model", arg="pose")


def place_on_floor(model, params: dict) -> dict:
    """Parameters that put the posed body in the world frame: +Y up -> +Z up (+90 deg about X,
    after the body's own global_orient), pelvis above the origin, lowest vertex at z = 0."""
    import numpy as np
    import torch

    from interact.body.rotations import axis_angle_to_matrix, matrix_to_axis_angle

    params = dict(params)
    to_world = torch.tensor([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # +90 deg about X
    own = torch.as_tensor(np.asarray(params.get("global_orient", np.zeros((1, 3))), dtype=np.float32)).reshape(1, 3)
    orient = matrix_to_axis_angle(to_world @ axis_angle_to_matrix(own))
    params["global_orient"] = orient.numpy().astype(np.float32)
    params.pop("transl", None)
    out = model(**params)
    v, pelvis = out.vertices[0], out.joints[0, 0]
    shift = torch.stack([-pelvis[0], -pelvis[1], -v[:, 2].min()])
    params["transl"] = shift.detach().cpu().numpy()[None].astype(np.float32)
    return params

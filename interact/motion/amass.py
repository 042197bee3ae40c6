"""motion.npz: the AMASS layout (`poses (T, 3J)` axis-angle root, body, then hands; `trans (T, 3)`;
`betas (K,)`; `gender`; `mocap_framerate`), world frame +Z up as AMASS, plus our smplx-style
per-frame parameters (`global_orient`, `body_pose`, `left_hand_pose`, `right_hand_pose`,
`transl`, each (T, D)), the posed `joints (T, J, 3)` and `planted (T, 2)` (left, right foot
bears weight).

AMASS stores hand poses without a hand mean (its SMPL+H is used with flat_hand_mean=True); for
a model with a hand mean, `poses` holds the mean added in, so a flat-hand-mean model reproduces
the same fingers. `body(**smplx_params(npz))` reproduces our world vertices exactly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from interact.errors import InteractError

SMPLX_KEYS = ("global_orient", "body_pose", "left_hand_pose", "right_hand_pose", "transl")


def amass_arrays(body, params: dict, fps: int, gender: str = "neutral") -> dict:
    """The AMASS keys for per-frame smplx-style `params` of `body`."""
    T = len(params["transl"])
    pieces = [params["global_orient"], params["body_pose"]]
    for side in ("left", "right"):
        key = f"{side}_hand_pose"
        if key in params:
            hand = np.asarray(params[key], np.float32)
            mean = body.hand_mean.get(side)
            pieces.append(hand + (mean.cpu().numpy() if mean is not None else 0.0))
    poses = np.concatenate([np.asarray(p, np.float32).reshape(T, -1) for p in pieces], 1)
    return {"poses": poses, "trans": np.asarray(params["transl"], np.float32),
            "betas": np.zeros(body.num_betas, np.float32), "gender": np.array(gender),
            "mocap_framerate": np.array(float(fps)), "surface_model_type": np.array(body.kind),
            "flat_hand_mean": np.array(True)}


def write_npz(path, body, params: dict, fps: int, joints: np.ndarray, gender: str = "neutral",
              planted: np.ndarray | None = None) -> Path:
    arrays = amass_arrays(body, params, fps, gender)
    if planted is not None:
        arrays["planted"] = np.asarray(planted, bool)          # (T, 2) left, right foot bears weight
    arrays.update({k: np.asarray(params[k], np.float32) for k in SMPLX_KEYS if k in params})
    arrays["joints"] = np.asarray(joints, np.float32)
    arrays["fps"] = np.array(fps)
    np.savez(path, **arrays)
    return Path(path)


def read_npz(path) -> dict:
    """Load a motion.npz (ours or AMASS's): smplx-style per-frame parameters and the frame rate."""
    path = Path(path)
    if not path.exists():
        raise InteractError(f"{path} does not exist; write one with `interact animate`")
    z = np.load(path, allow_pickle=False)
    if "transl" in z.files:
        out = {k: z[k] for k in SMPLX_KEYS if k in z.files}
    elif "poses" in z.files and "trans" in z.files:
        poses = z["poses"]
        out = {"global_orient": poses[:, :3], "body_pose": poses[:, 3:66], "transl": z["trans"]}
        if poses.shape[1] >= 156:
            out["left_hand_pose"], out["right_hand_pose"] = poses[:, 66:111], poses[:, 111:156]
    else:
        raise InteractError(f"{path} is not a motion file: it has neither smplx-style `transl` nor AMASS `poses`/`trans`")
    fps = float(z["mocap_framerate"]) if "mocap_framerate" in z.files else 30.0
    out = {k: np.asarray(v, np.float32) for k, v in out.items()}
    return {"params": out, "fps": fps, "joints": z["joints"] if "joints" in z.files else None}

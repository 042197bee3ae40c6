"""SMPL-family body models: files, linear blend skinning, skeletons, body parts, the open default body.

    from interact.body import BodyModel
    model = BodyModel.default()                      # or BodyModel.from_file("models/smplx")
    out = model(body_pose=pose, transl=t)            # out.vertices (B,V,3), out.joints (B,J,3)

Exports resolve lazily, so importing a light submodule (skeleton, parts_vocab) does not import torch.
"""

from interact import lazy_exports

_EXPORTS = {
    "BodyModel": "interact.body.model", "BodyOutput": "interact.body.model", "ShapedBody": "interact.body.model",
    "ModelData": "interact.body.model_file", "load_model_file": "interact.body.model_file",
    "PART_NAMES": "interact.body.parts_vocab", "JOINT_NAMES": "interact.body.skeleton",
    "SMPL_BODY_JOINTS": "interact.body.skeleton",
}
__all__ = sorted(_EXPORTS)


__getattr__ = lazy_exports(__name__, _EXPORTS)

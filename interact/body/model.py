"""`BodyModel`: one data-driven class for SMPL, SMPL+H and SMPL-X (and the shipped open body).

    model = BodyModel.from_file("models/smplx", gender="neutral")   # or BodyModel.default()
    out = model(betas=b, body_pose=p, global_orient=g, transl=t)    # smplx-style keywords
    out.vertices, out.joints                                         # (B,V,3), (B,J,3)

For optimisation with fixed shape, `model.shaped(betas)` caches every shape-dependent term and
returns a `ShapedBody`, optionally restricted to a vertex subset (exact on those vertices) and
with some pose parameters frozen (their pose-blend-shape part folded into a constant).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import torch

from interact.body.lbs import (KinematicChain, SkinningBasis, blend_shapes, pose_features, skin, skin_shared,
                               skinning_basis, skinning_blocks, vertices_to_joints)
from interact.body.model_file import ModelData, load_model_file
from interact.body.rotations import axis_angle_to_matrix
from interact.body.skeleton import JOINT_NAMES, POSE_LAYOUT
from interact.errors import InteractError

ASSETS = Path(__file__).parent / "assets"
DEFAULT_VARIANTS = {"full": "default_body.npz", "lite": "default_body_lite.npz"}
HAND_PARAMS = ("left_hand_pose", "right_hand_pose")


@dataclass
class BodyOutput:
    vertices: torch.Tensor      # (B, V, 3) (or (B, V', 3) for a vertex subset)
    joints: torch.Tensor        # (B, J, 3) the model's regressed joints, posed
    rotations: torch.Tensor     # (B, J, 3, 3) world rotation of each joint's frame
    rotmats: torch.Tensor       # (B, J, 3, 3) local (parent-relative) rotations = the full pose

    @property
    def transforms(self) -> torch.Tensor:
        """(B, J, 4, 4) global joint transforms: joint frame -> world."""
        B, J = self.joints.shape[:2]
        T = torch.zeros(B, J, 4, 4, dtype=self.joints.dtype, device=self.joints.device)
        T[..., :3, :3] = self.rotations
        T[..., :3, 3] = self.joints
        T[..., 3, 3] = 1.0
        return T


class BodyModel:
    """A SMPL-family body model. Construct with `from_file` or `default`."""

    def __init__(self, data: ModelData, num_betas: int | None = None, num_expression_coeffs: int = 10,
                 use_pca: bool = False, num_pca_comps: int = 6, flat_hand_mean: bool = False,
                 device: str | torch.device = "cpu"):
        self.data = data
        self.kind = data.kind
        self.device = torch.device(device)
        f32 = dict(dtype=torch.float32, device=self.device)
        K = data.shapedirs.shape[-1]
        self.num_betas = K if num_betas is None else min(int(num_betas), K)
        self.v_template = torch.as_tensor(data.v_template, **f32)
        self.shapedirs = torch.as_tensor(data.shapedirs[:, :, : self.num_betas], **f32)  # (V,3,K)
        self.exprdirs = None
        self.num_expression_coeffs = 0
        if data.exprdirs is not None and num_expression_coeffs > 0:
            self.num_expression_coeffs = min(num_expression_coeffs, data.exprdirs.shape[-1])
            self.exprdirs = torch.as_tensor(data.exprdirs[:, :, : self.num_expression_coeffs], **f32)
        self.posedirs = None  # (P, V*3), as smplx stores it; None when the file's are zero
        if data.posedirs is not None:
            P = data.posedirs.shape[-1]
            self.posedirs = torch.as_tensor(data.posedirs.reshape(-1, P).T.copy(), **f32)
        self.J_regressor = torch.as_tensor(data.J_regressor, **f32)
        self.weights = torch.as_tensor(data.weights, **f32)
        self.parents = data.parents
        self.faces = data.faces
        self.chain = KinematicChain(self.parents)

        self.use_pca = bool(use_pca) and self.kind != "smpl"
        self.num_pca_comps = num_pca_comps
        self.flat_hand_mean = flat_hand_mean
        self.hand_components = {}
        if self.use_pca:
            if set(data.hands_components) != {"left", "right"}:
                raise InteractError(f"{data.source} has no hand PCA components (not merged with MANO); "
                                    "use use_pca=False for full 45-D hand poses")
            for side, comps in data.hands_components.items():
                self.hand_components[side] = torch.as_tensor(comps[:num_pca_comps], **f32)
        self.hand_mean = {}
        if self.kind != "smpl" and not flat_hand_mean:
            for side, mean in data.hands_mean.items():
                self.hand_mean[side] = torch.as_tensor(mean, **f32)

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def from_file(cls, path: str | Path, gender: str = "neutral", kind: str | None = None, **options) -> "BodyModel":
        """Load a SMPL / SMPL+H / SMPL-X file (.npz or .pkl), or a folder laid out as smplx expects."""
        return cls(load_model_file(path, gender=gender, kind=kind), **options)

    @classmethod
    def default(cls, variant: str = "full", **options) -> "BodyModel":
        """The shipped open body (SMPL+H layout, derived from anny / MakeHuman; see assets/NOTICE)."""
        if variant not in DEFAULT_VARIANTS:
            raise InteractError(f"unknown default body variant {variant!r}; use one of {', '.join(DEFAULT_VARIANTS)}")
        path = ASSETS / DEFAULT_VARIANTS[variant]
        if not path.exists():
            raise InteractError(f"the default body asset {path} is missing; reinstall interact or run "
                                "tools/build_default_body.py")
        return cls.from_file(path, **options)

    @classmethod
    def load(cls, body=None, gender: str = "neutral") -> "BodyModel":
        """`body` as a model: None or 'default' gives the shipped body, a BodyModel is itself, a
        path is a model file (`from_file`)."""
        if body is None or (isinstance(body, str) and body == "default"):
            return cls.default()
        if isinstance(body, cls):
            return body
        return cls.from_file(body, gender=gender)

    def to(self, device) -> "BodyModel":
        device = torch.device(device)
        if device == self.device:
            return self
        return type(self)(self.data, self.num_betas, self.num_expression_coeffs or 10, self.use_pca,
                          self.num_pca_comps, self.flat_hand_mean, device)

    # -- properties ---------------------------------------------------------------------------

    @property
    def num_joints(self) -> int:
        return len(self.parents)

    @property
    def num_vertices(self) -> int:
        return self.v_template.shape[0]

    @property
    def joint_names(self) -> tuple[str, ...]:
        return JOINT_NAMES[self.kind]

    @property
    def pose_layout(self) -> tuple[tuple[str, int], ...]:
        return POSE_LAYOUT[self.kind]

    @property
    def name(self) -> str:
        return f"{self.kind}:{Path(self.data.source).name}"

    @cached_property
    def dominant_joint(self) -> np.ndarray:
        """(V,) index of the joint with the largest skinning weight on each vertex."""
        return np.asarray(self.data.weights).argmax(1)

    @cached_property
    def rest_planes(self) -> dict:
        """The rest shape's linear model, laid out once: `template` (1, V) x3 coordinate planes,
        `shapedirs`/`exprdirs` (K, V) x3, and the joints they regress to (`J_template` (1, J, 3),
        `J_shapedirs`/`J_exprdirs` (K, J*3)). A shape is then three GEMMs, with no copies."""
        out = {"template": tuple(self.v_template[None, :, c].contiguous() for c in range(3)),
               "J_template": vertices_to_joints(self.J_regressor, self.v_template[None])}
        for key in ("shapedirs", "exprdirs"):
            d = getattr(self, key)
            if d is None or d.shape[-1] == 0:
                continue
            d = d.permute(2, 0, 1)                                          # (K, V, 3)
            out[key] = tuple(d[..., c].contiguous() for c in range(3))
            out["J_" + key] = vertices_to_joints(self.J_regressor, d).reshape(d.shape[0], -1)
        return out

    @cached_property
    def weights_t(self) -> torch.Tensor:
        """(J, V) transposed skinning weights, contiguous."""
        return self.weights.T.contiguous()

    @cached_property
    def posedirs_planes(self) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor] | None:
        """Pose blend shapes as three coordinate planes, each (P, V): the layout skinning reads,
        made once (a ShapedBody per batch of shapes then copies nothing)."""
        if self.posedirs is None:
            return None
        P = _planar_posedirs(self.posedirs).reshape(self.posedirs.shape[0], 3, -1)
        return tuple(P[:, c].contiguous() for c in range(3))

    @cached_property
    def parts(self) -> dict[str, np.ndarray]:
        """Body-part vertex groups (see `interact.body.parts`), derived from weights and geometry."""
        from interact.body.parts import body_parts

        return body_parts(self)

    def skinning_order(self, vertex_ids: np.ndarray) -> np.ndarray:
        """`vertex_ids` listed block by block of their skinning basis (`lbs.skinning_blocks`): a
        subset in this order is skinned with no permutation of its vertices."""
        ids = np.asarray(vertex_ids)
        blocks = skinning_blocks(self.weights[torch.as_tensor(ids, device=self.device)])
        return ids[torch.cat(blocks).cpu().numpy()]

    def even_subset(self, n: int, part: str | None = None) -> np.ndarray:
        """About `n` vertex ids spread evenly over the rest surface (or over one body part);
        cached per model."""
        from interact.body.subset import even_subset

        cache = self.__dict__.setdefault("_subset_cache", {})
        if (n, part) not in cache:
            ids = np.arange(self.num_vertices) if part is None else self.parts[part]
            cache[(n, part)] = ids[even_subset(self.data.v_template[ids], n)]
        return cache[(n, part)]

    def param_dims(self) -> dict[str, int]:
        """Width of each smplx-style parameter for this model."""
        dims = {"betas": self.num_betas, "transl": 3}
        for name, n in self.pose_layout:
            dims[name] = 3 * n
        if self.use_pca:
            for name in HAND_PARAMS:
                dims[name] = self.num_pca_comps
        if self.kind == "smplx":
            dims["expression"] = self.num_expression_coeffs
        return dims

    def zero_params(self, batch_size: int = 1) -> dict[str, torch.Tensor]:
        return {k: torch.zeros(batch_size, d, device=self.device) for k, d in self.param_dims().items()}

    # -- forward ------------------------------------------------------------------------------

    def __call__(self, validate: bool = True, **params) -> BodyOutput:
        """Pose the body with smplx-style keyword arguments. Parameters left out are zeros at the
        batch size of those given."""
        params = self._prepare(params) if validate else params
        betas = params.pop("betas", None)
        expression = params.pop("expression", None)
        return self.shaped(betas, expression)(validate=False, **params)

    def shaped(self, betas=None, expression=None, vertex_ids=None, frozen: dict | None = None) -> "ShapedBody":
        """A body of fixed shape with every shape-dependent term cached (see `ShapedBody`)."""
        return ShapedBody(self, betas, expression, vertex_ids, frozen)

    def full_pose(self, params: dict[str, torch.Tensor], batch_size: int) -> torch.Tensor:
        """Stack smplx-style pose parameters (axis-angle) into (B, J, 3), applying hand PCA and means."""
        pieces = []
        for name, n in self.pose_layout:
            value = params.get(name)
            if name in HAND_PARAMS:
                side = name.split("_")[0]
                if value is not None and self.use_pca:
                    value = value @ self.hand_components[side]
                if side in self.hand_mean:
                    value = self.hand_mean[side].expand(batch_size, -1) if value is None else value + self.hand_mean[side]
            if value is None:
                value = torch.zeros(batch_size, 3 * n, device=self.device)
            elif name == "body_pose" and self.kind == "smpl" and value.shape[-1] == 63:
                value = torch.cat([value, value.new_zeros(value.shape[0], 6)], -1)  # no hand joints given
            pieces.append(value.reshape(batch_size, n, 3))
        return torch.cat(pieces, 1)

    def _prepare(self, params: dict) -> dict[str, torch.Tensor]:
        """Check names, shapes and values of user parameters; convert to float32 tensors."""
        dims = self.param_dims()
        unknown = sorted(set(params) - set(dims))
        if unknown:
            raise InteractError(f"unknown body parameter(s) {', '.join(unknown)} for a {self.kind} model; "
                                f"expected some of {', '.join(dims)}")
        out, batch = {}, set()
        for name, value in params.items():
            if value is None:
                continue
            t = torch.as_tensor(value, dtype=torch.float32, device=self.device)
            if t.ndim == 3 and t.shape[-1] == 3 and name not in ("betas", "expression", "transl"):
                t = t.reshape(t.shape[0], -1)
            if t.ndim == 1:
                t = t[None]
            width = dims[name]
            ok_width = t.shape[-1] == width or (name == "body_pose" and self.kind == "smpl" and t.shape[-1] == 63)
            if name in ("betas", "expression"):
                ok_width = 0 < t.shape[-1] <= width or (t.shape[-1] == 0)
            if t.ndim != 2 or not ok_width:
                want = f"(B, <= {width})" if name in ("betas", "expression") else f"(B, {width})"
                raise InteractError(f"{name} has shape {tuple(t.shape)}; expected {want} for this {self.kind} model")
            if not torch.isfinite(t).all():
                raise InteractError(f"{name} contains NaN or infinite values; pass finite numbers")
            if name not in ("betas", "expression") or t.shape[0] != 1:
                batch.add(t.shape[0])
            out[name] = t
        if len(batch) > 1:
            raise InteractError(f"body parameters have different batch sizes {sorted(batch)}; give all the same B")
        return out


def _planar_posedirs(posedirs: torch.Tensor, vertex_ids: torch.Tensor | None = None) -> torch.Tensor:
    """(P, V*3) pose blend shapes -> (P, 3*V'), coordinate-major, on `vertex_ids` (all if None)."""
    P = posedirs.reshape(posedirs.shape[0], -1, 3)
    if vertex_ids is not None:
        P = P[:, vertex_ids]
    return P.transpose(1, 2).reshape(P.shape[0], -1)


class ShapedBody:
    """A body of fixed shape (betas, expression): the shaped template and rest joints are computed
    once. Optionally:

    - `vertex_ids`: pose only these vertices (exact on them): the optimiser's reduced mode;
    - `frozen`: pose parameters held fixed (e.g. {"left_hand_pose": (1,45) tensor}); their
      pose-blend-shape contribution is folded into a constant and they need not be passed.
    """

    def __init__(self, model: BodyModel, betas=None, expression=None, vertex_ids=None, frozen=None):
        self.model = model
        dev = model.device
        self.vertex_ids = None if vertex_ids is None else torch.as_tensor(np.asarray(vertex_ids), dtype=torch.long, device=dev)
        planes = model.rest_planes
        xs, J_rest = planes["template"], planes["J_template"]      # (1, V) x3 and (1, J, 3)
        for coeffs, key in ((betas, "shapedirs"), (expression, "exprdirs")):
            if coeffs is None or coeffs.shape[-1] == 0 or key not in planes:
                continue
            k = coeffs.shape[-1]
            xs = tuple(torch.addmm(x, coeffs, d[:k]) for x, d in zip(xs, planes[key]))
            J_rest = J_rest + blend_shapes(coeffs, planes["J_" + key][:k])
        self.J_rest = J_rest                                               # (1|B, J, 3)
        if self.vertex_ids is not None:
            xs = tuple(x[:, self.vertex_ids] for x in xs)
        self.xs = xs                                                       # rest vertices, planar: (1|B, V') x3
        self.weights = model.weights if self.vertex_ids is None else model.weights[self.vertex_ids]
        self.weights_t = model.weights_t if self.vertex_ids is None else self.weights.T.contiguous()

        self.frozen = {}
        self.frozen_joints = np.zeros(model.num_joints, dtype=bool)
        start = 0
        for name, n in model.pose_layout:
            if frozen and name in frozen:
                self.frozen[name] = torch.as_tensor(frozen[name], dtype=torch.float32, device=dev).reshape(1, -1)
                self.frozen_joints[start:start + n] = True
            start += n
        self.posedirs = None     # 3 x (P_active, V'): pose blend shapes (per coordinate) of joints not frozen
        self.pose_offset = None  # (1, 3, V') constant pose blend shape of the frozen joints
        if model.posedirs is not None:
            active = np.repeat(~self.frozen_joints[1:], 9)
            self.active_features = torch.as_tensor(np.nonzero(active)[0], device=dev)
            if self.vertex_ids is None and not self.frozen:  # the whole body, every joint: laid out once per model
                self.posedirs = model.posedirs_planes
            else:
                P = _planar_posedirs(model.posedirs, self.vertex_ids)
                if self.frozen:
                    fixed = torch.as_tensor(np.nonzero(~active)[0], device=dev)
                    rot = axis_angle_to_matrix(model.full_pose(self.frozen, 1))
                    self.pose_offset = (pose_features(rot)[:, fixed] @ P[fixed]).reshape(1, 3, -1)
                if len(self.active_features) > 0:
                    Pa = P[self.active_features].reshape(len(self.active_features), 3, -1)
                    self.posedirs = tuple(Pa[:, c].contiguous() for c in range(3))

    @property
    def faces(self) -> np.ndarray:
        return self.model.faces

    @cached_property
    def v_rest(self) -> torch.Tensor:
        """(1|B, V', 3) rest vertices of this shape."""
        return torch.stack(self.xs, -1)

    @cached_property
    def basis(self) -> SkinningBasis:
        """Skinning basis of the shared rest shape (used when no pose blend shapes apply)."""
        x = torch.stack(self.xs, 1)
        x = x if self.pose_offset is None else x + self.pose_offset
        return skinning_basis(self.weights, x[0].T)

    def __call__(self, validate: bool = True, **params) -> BodyOutput:
        """Pose with smplx-style pose keywords (no betas/expression: they are fixed here)."""
        if validate:
            if "betas" in params or "expression" in params:
                raise InteractError("a ShapedBody has fixed betas/expression; build another with model.shaped(...)")
            params = self.model._prepare(params)
        transl = params.pop("transl", None)
        sizes = [v.shape[0] for v in params.values() if v is not None]
        if transl is not None:
            sizes.append(transl.shape[0])
        B = max(sizes + [self.xs[0].shape[0], 1])
        params.update({k: v.expand(B, -1) for k, v in self.frozen.items()})
        rotmats = axis_angle_to_matrix(self.model.full_pose(params, B))
        return self.pose_rotmats(rotmats, transl)

    def pose_rotmats(self, rotmats: torch.Tensor, transl: torch.Tensor | None = None) -> BodyOutput:
        """The core: local joint rotations (B, J, 3, 3) (and optional (B, 3) translation) -> output."""
        B = rotmats.shape[0]
        J_rest = self.J_rest.expand(B, -1, -1)
        joints, R_world, A = self.model.chain(rotmats, J_rest)
        if self.posedirs is None and self.xs[0].shape[0] == 1:
            verts = skin_shared(self.basis, A)  # rest shape shared by the batch: a GEMM a block
        else:
            xs = self.xs
            if self.posedirs is not None:
                feats = pose_features(rotmats)
                if len(self.active_features) < feats.shape[1]:
                    feats = feats[:, self.active_features]
                xs = tuple(torch.addmm(x, feats, P) if x.shape[0] == B else x + feats @ P
                           for x, P in zip(xs, self.posedirs))
            if self.pose_offset is not None:
                xs = tuple(x + self.pose_offset[:, c] for c, x in enumerate(xs))
            verts = skin(self.weights_t, A, xs)
        if transl is not None:
            verts = verts + transl[:, None]
            joints = joints + transl[:, None]
        return BodyOutput(vertices=verts, joints=joints, rotations=R_world, rotmats=rotmats)

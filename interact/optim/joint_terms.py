"""The terms that read only the joints and the pose (the pose encoder's alignment, the posecode
text score, self-penetration, the pose prior, joint limits and the pose regularisers), with their
gradient in the packed parameters, apart from the vertex terms: in a second process on a second
core while the solver poses the vertices and evaluates the scene, or in the solver's process.

Either way the computation is the same, in the same order, with the same noise for the pose
encoder: a preset gives the same bodies in one process or two. The second
process is forked once, after the solver's `Problem` is built, so it shares the body, the text
score and the encoder without loading them again; each iteration the parameters and the answers
go through shared memory.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
import traceback

import numpy as np
import torch

from interact.body.lbs import KinematicChain
from interact.body.rotations import axis_angle_to_matrix, rot6d_to_matrix
from interact.errors import InteractError
from interact.optim.candidates import BODY_JOINTS
from interact.text.pose.alignment import root_offset

NAMES = ("self_penetration", "limits", "pose_reg", "prior", "hand_reg", "text", "alignment")


def available(config, device) -> bool:
    """A second process helps on a CPU with a core to spare; fork (Linux) shares the loaded models.
    Not from a daemonic process (an evaluation pool's worker: the pool already fills the cores)."""
    if config.processes < 2 or torch.device(device).type != "cpu" or not sys.platform.startswith("linux"):
        return False
    if mp.current_process().daemon:
        return False
    return len(os.sched_getaffinity(0)) >= 2


class Joints:
    """The world joints the terms read (the 22 body joints and the self-penetration capsules'
    ends), from the optimiser's parameters: the kinematic chain of those joints and their
    ancestors alone, no vertex skinned. The other joints of the (B, J, 3) result are zero.

    With `copies`, the same chain call also poses the pose encoder's noisy copies of the pose
    on the encoder's own skeleton (its rows after the bodies': one Rodrigues call and one chain
    for both, not two of each), and returns them for `AlignmentModel.score_posed`."""

    def __init__(self, problem, copies: int = 0):
        body = problem.body
        parents = np.asarray(body.parents)
        used = set(range(min(BODY_JOINTS, len(parents)))) | set(np.asarray(problem.self_contact.segments, int).ravel().tolist())
        for j in list(used):
            while parents[j] >= 0:
                j = int(parents[j])
                used.add(j)
        keep = np.array(sorted(used))                       # SMPL numbers parents before children
        at = {j: i for i, j in enumerate(keep)}
        self.chain = KinematicChain(np.array([at[p] if p >= 0 else -1 for p in parents[keep]]))
        self.keep = torch.as_tensor(keep, device=problem.device)
        self.body = body
        self.J_rest = body.shaped().J_rest[:, self.keep]
        self.align = problem.align if copies > 0 else None
        self.copies = copies
        if self.align is not None:   # the encoder's 22 joints are the chain's first 22; the rest stay still
            rest = self.J_rest.new_zeros(len(keep), 3)
            rest[:BODY_JOINTS] = self.align.rest.to(rest)
            self.align_rest = rest
            self.still = torch.eye(3, device=problem.device).expand(len(keep) - BODY_JOINTS, 3, 3)

    def __call__(self, params: dict):
        """(B, J, 3) world joints, and with `copies` the encoder's posed copies (rotations, roots,
        joints) for `AlignmentModel.score_posed`, else None."""
        B = params["body_pose"].shape[0]
        p = {"body_pose": params["body_pose"]}
        if params.get("hands") is not None:
            p["left_hand_pose"], p["right_hand_pose"] = params["hands"][:, :45], params["hands"][:, 45:]
        local = self.body.full_pose(p, B)[:, self.keep[1:]]
        root = rot6d_to_matrix(params["orient6d"])
        if self.align is None:
            rot = torch.cat([root[:, None], axis_angle_to_matrix(local)], 1)
            some = self.chain(rot, self.J_rest.expand(B, -1, -1))[0] + params["transl"][:, None]
            return self._scatter(some), None
        n, K = self.copies * B, len(self.keep)
        noisy = self.align.noisy(params["body_pose"], self.copies).reshape(n, BODY_JOINTS - 1, 3)
        rot = axis_angle_to_matrix(torch.cat([local.reshape(-1, 3), noisy.reshape(-1, 3)]))
        mine, theirs = rot[: B * (K - 1)].view(B, K - 1, 3, 3), rot[B * (K - 1):].view(n, BODY_JOINTS - 1, 3, 3)
        roots = root.repeat(self.copies, 1, 1)
        rot = torch.cat([torch.cat([root[:, None], mine], 1),
                         torch.cat([roots[:, None], theirs, self.still.expand(n, -1, -1, -1)], 1)])
        rest = torch.cat([self.J_rest.expand(B, -1, -1), self.align_rest.expand(n, -1, -1)])
        posed = self.chain(rot, rest)[0]
        copies = posed[B:, :BODY_JOINTS] + root_offset(self.align.rest, roots)
        return self._scatter(posed[:B] + params["transl"][:, None]), (theirs, roots, copies)

    def _scatter(self, some: torch.Tensor) -> torch.Tensor:
        return some.new_zeros(some.shape[0], self.body.num_joints, 3).index_copy(1, self.keep, some)


class _Terms:
    """The computation itself, the same in either process: the terms of one stage at the packed
    parameters x and their gradient in x. The pose encoder's noise comes from the process's random
    generator, which nothing else draws from while the solver runs: a forked process starts with
    the solver's, so both ways draw the same noise."""

    def __init__(self, problem, config):
        self.problem, self.config = problem, config
        aligned = problem.align is not None and config.weights.alignment
        self.joints = Joints(problem, config.alignment_copies if aligned else 0)
        self.state = None

    def stage(self, ids, moving, widths, fixed, seeds, relaxed) -> None:
        from interact.optim.objective import Objective

        self.state = (Objective(self.problem, self.config, ids), moving, widths, fixed, seeds, relaxed)

    def __call__(self, x: torch.Tensor, grad: bool) -> tuple[torch.Tensor, torch.Tensor | None]:
        """(B, len(NAMES)) values and, with `grad`, x's (B, D) gradient."""
        if self.state is None:
            raise InteractError("no stage was announced to the joint terms")
        objective, moving, widths, fixed, seeds, relaxed = self.state
        with torch.set_grad_enabled(grad):
            x = x.detach().requires_grad_(grad)
            params = {**fixed, **dict(zip(moving, x.split(widths, 1)))}
            joints, copies = self.joints(params)
            terms = objective.joint_terms(joints, params, seeds, relaxed, copies)
            if grad:
                objective.total(terms).sum().backward()
        return torch.stack([terms[n].detach() for n in NAMES], 1), (x.grad if grad else None)


class JointTerms:
    """The joint terms in this process: `stage(...)` at each stage's start, then `ask(x)` before the
    solver's own work and `answer()` after it, the terms by name and x's gradient (None with
    `grad=False`)."""

    def __init__(self, problem, config):
        self.terms = _Terms(problem, config)
        self.question = None

    def stage(self, ids, moving: list[str], widths: list[int], fixed: dict, seeds, relaxed) -> None:
        """A stage starts: its vertex subset, the moving groups packed in x and their widths, the
        parameters held fixed, and the seed poses the regularisers pull toward."""
        self.terms.stage(ids, moving, widths, fixed, seeds, relaxed)

    def ask(self, x: torch.Tensor, grad: bool = True) -> None:
        self.question = (x.detach(), grad)

    def answer(self) -> tuple[dict[str, torch.Tensor], torch.Tensor | None]:
        values, g = self.terms(*self.question)
        return dict(zip(NAMES, values.unbind(1))), g

    def close(self) -> None:
        pass


def start(problem, config, device, capacity: tuple[int, int]):
    """The joint terms in a second process where one helps (`available`), else in this one."""
    return JointTermsProcess(problem, config, capacity) if available(config, device) else JointTerms(problem, config)


class JointTermsProcess:
    """`JointTerms` in a second process (forked: it shares the loaded models), the parameters and
    answers through shared memory."""

    def __init__(self, problem, config, capacity: tuple[int, int]):
        ctx = mp.get_context("fork")
        self.x = torch.zeros(capacity, device="cpu").share_memory_()
        self.grad = torch.zeros(capacity, device="cpu").share_memory_()
        self.values = torch.zeros(capacity[0], len(NAMES), device="cpu").share_memory_()
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_serve, args=(child, problem, config, self.x, self.grad, self.values),
                                daemon=True, name="interact-joint-terms")
        self.proc.start()
        child.close()
        self.question = None

    def stage(self, ids, moving: list[str], widths: list[int], fixed: dict, seeds, relaxed) -> None:
        self.conn.send(("stage", ids, moving, widths, fixed, seeds, relaxed))

    def ask(self, x: torch.Tensor, grad: bool = True) -> None:
        self.question = (x.shape, grad)
        self.x[: x.shape[0], : x.shape[1]] = x.detach()
        self.conn.send(("step", x.shape[0], x.shape[1], grad))

    def answer(self) -> tuple[dict[str, torch.Tensor], torch.Tensor | None]:
        try:
            reply = self.conn.recv()
        except EOFError:
            raise InteractError("the joint-terms process stopped; run with `processes: 1` in the config") from None
        if reply != "ok":
            raise InteractError(f"the joint-terms process failed: {reply}")
        (B, D), grad = self.question
        values = self.values[:B].clone()
        return dict(zip(NAMES, values.unbind(1))), (self.grad[:B, :D].clone() if grad else None)

    def close(self) -> None:
        try:
            self.conn.send(("stop",))
        except (BrokenPipeError, OSError):
            pass
        self.proc.join(timeout=2.0)
        if self.proc.is_alive():
            self.proc.terminate()
        self.conn.close()


def _serve(conn, problem, config, x_buf, grad_buf, values_buf) -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)   # Ctrl-C is the solver's: it stops this process
    torch.set_num_threads(1)
    terms = _Terms(problem, config)
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg[0] == "stop":
            return
        try:
            if msg[0] == "stage":
                terms.stage(*msg[1:])
                continue
            B, D, grad = msg[1:]
            values, g = terms(x_buf[:B, :D], grad)
            values_buf[:B] = values
            if grad:
                grad_buf[:B, :D] = g
            conn.send("ok")
        except Exception:   # the solver raises it with the traceback's last line
            conn.send(traceback.format_exc().strip().splitlines()[-1])

"""What the viewer says and colours about a candidate, measured on its mesh."""

from __future__ import annotations

import numpy as np


def test_self_contacts_light_up_only_where_the_two_surfaces_meet():
    from types import SimpleNamespace

    from interact.body import BodyModel
    from interact.viz.scores import self_touching

    body = BodyModel.default()
    rest = body().vertices[0].detach().numpy()
    near = SimpleNamespace(body=body, self_contacts=[{"body_part": "left_forearm", "surface": "left_elbow"}])
    far = SimpleNamespace(body=body, self_contacts=[{"body_part": "right_hand", "surface": "forehead"}])
    kept_apart = SimpleNamespace(body=body, self_contacts=[{"body_part": "left_forearm", "surface": "left_elbow",
                                                            "apart": True}])
    mask = self_touching(near, rest)
    assert 0 < mask.sum() < 0.05 * len(rest)
    assert set(np.nonzero(mask)[0]) <= set(body.parts["left_forearm"]) | set(body.parts["left_elbow"])
    assert not self_touching(far, rest).any() and not self_touching(kept_apart, rest).any()

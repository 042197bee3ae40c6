"""Drive to text for the action library, from the rest pose and from a seated start, judged by
geometry on the full mesh (posecodes re-evaluated, every self-contact within 2 cm). The whole
library takes minutes (tests/text/drive.py; the README gives the full count); the suite runs
every twelfth action, both starts, in one batch."""

import torch

from interact.text.pose.actions import load
from tests.text.drive import drive, seated_pose


def test_actions_are_reached_from_rest_and_seated(bodies):
    names = sorted(load())[::12]
    phrases = [load()[n].phrases[0] for n in names]
    start = torch.cat([torch.zeros(len(names), 63), seated_pose(len(names))])
    _, rows = drive(bodies.model, phrases + phrases, start, iters=100)
    failed = {f"{n} ({'rest' if k < len(names) else 'seated'})": r for k, (n, r) in enumerate(zip(names + names, rows))
              if not r["ok"]}
    assert len(names) >= 5
    assert not failed, failed

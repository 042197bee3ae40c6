"""Held-out paraphrases of self-contacts, one or two per surface the issue names, written before
any result was looked at (none is a phrasing of the vocabulary or the tests). They measure the
parser's matching; they are never tuned to. Each maps to the touches it must yield: (part,
surface options, kept apart)."""

HELDOUT_TOUCHES = {
    "scratching the top of his head with the right hand": [("right_hand", ("head", "crown"), False)],
    "pressing the left palm against the forehead": [("left_hand", ("forehead",), False)],
    "holding the right hand to the right ear": [("right_hand", ("right_ear",), False)],
    "shielding both eyes with the hands": [("left_hand", ("eyes",), False), ("right_hand", ("eyes",), False)],
    "covering her mouth with the left hand": [("left_hand", ("mouth",), False)],
    "propping the chin on the right hand": [("right_hand", ("chin",), False)],
    "rubbing the back of the neck with the right hand": [("right_hand", ("neck",), False)],
    "laying the right hand flat on the chest": [("right_hand", ("chest",), False)],
    "both hands resting on the stomach": [("left_hand", ("belly",), False), ("right_hand", ("belly",), False)],
    "gripping the left shoulder with the right hand": [("right_hand", ("left_shoulder",), False)],
    "fists planted on the hips": [("left_hand", ("left_hip",), False), ("right_hand", ("right_hip",), False)],
    "slapping the right thigh with the right hand": [("right_hand", ("right_thigh",), False)],
    "left hand resting on the left kneecap": [("left_hand", ("left_knee",), False)],
    "rubbing the right shin with the right hand": [("right_hand", ("right_shin",), False)],
    "grabbing the left foot with the left hand": [("left_hand", ("left_foot",), False)],
    "right hand pressed against the lower back": [("right_hand", ("back", "lower_back"), False)],
    "clasping the left hand with the right": [("right_hand", ("left_hand", "left_palm"), False)],
    "holding the right elbow with the left hand": [("left_hand", ("right_elbow",), False)],
    "resting the left ankle on the right knee": [("left_foot", ("right_knee",), False)],
    "right foot propped against the left thigh": [("right_foot", ("left_thigh",), False)],
    "hugging the right knee to the chest": [("right_knee", ("chest",), False)],
    "keeping the hands away from the face": [("right_hand", ("face",), True)],
}

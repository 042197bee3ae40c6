"""The tolerances interact's measures and checks use, in one table (metres unless named otherwise).

    from interact import tolerances as tol
    holds = distance <= tol.CONTACT

Each name has one meaning wherever it is used: the optimiser's verification, a suite's checks (pose
and motion alike), the viewer and the motion builder. A suite check's `within`, `min` or `max`
overrides its default here for that check only.
"""

# contact between surfaces
CONTACT = 0.02          # a requested contact holds within this: a body part on an object part (a `relation`
                        # check, the report's verified relations), a body part on another surface of the body
                        # (`self_contact`), a vertex the viewer marks as touching
NEAR = 0.03             # a joint near a part (`near`), a foot on a surface (`feet_on`), a vertex resting on a
                        # support below it (`not_floating`), a foot bearing weight in a motion's key state
APART = 0.05            # body surfaces asked to stay apart ("not touching the face") are farther than this
NEAR_CONTACT = 0.01     # the evaluation's "near contact" metric: some vertex within this of the scene
                        # (interact's own; the literature's contact score has no tolerance)
TOUCH_SAMPLES = 0.025   # two even samples of body surfaces touch within this (a sample lies up to ~1 cm off
                        # the nearest vertex, so it reads CONTACT on the full mesh)

# collision
PENETRATION_MAX = 0.02  # the deepest penetration a verified body or a `penetration` check accepts
NON_COLLISION_MIN = 0.98  # a verified body keeps at least this fraction of vertices outside the scene

# feet in motion
NEAR_SUPPORT = 0.05     # foot skating counts the frames a foot is within this of its support (the
                        # text-to-motion literature's 5 cm)
SAME_PLACE = 0.05       # a foot within this of where it stood has not moved; floor heights this close are level

# angles (degrees)
TORSO_DEG = 30.0        # a `torso` check's default: the trunk within this of vertical / horizontal
FACING_DEG = 60.0       # a `torso` check's `facing`: the chest within this of straight up / down

"""The parser's similarity thresholds (MiniLM cosine) and posture tables.

Thresholds were tuned on tests/text/test_parse.py's prompts; held-out paraphrases measure them.
"""

T_BODY = 0.80        # an n-gram names a body part
TIE = 1e-4           # similarities this close are equal (one word's embedding against itself: 1 +- float error)
T_OBJECT = 0.65      # an n-gram names a scene object or part
T_MISSING = 0.80     # an n-gram names a common object ...
T_NAME = 0.80        # ... and is this far from every scene name and absent from the scene's words: missing
FLOOR_PENALTY = 0.10  # a clause naming no object sits / lies / leans on furniture before the floor
T_AFF = 0.60         # a clause asks for an affordance (no object named)
T_AFF_OBJ = 0.50     # ... when it names the affordance's object
T_AFF_EXPLICIT = 0.72  # ... when it also names a body part (the relation comes from the words)
T_POSTURE = 0.60     # a clause states a posture
T_POSTURE_EXPLICIT = 0.75  # ... a clause that names a contact, too
T_POSE = 0.40        # a clause reads like a pose description
T_KIND = 0.75        # a verb says the contact kind
T_ACTION = 0.72      # a clause names an action of the library (it then explains words such as "tree")
T_ACTION_OTHER = 0.62  # ... a clause that is no pose phrase otherwise (unrelated clauses score up to ~0.58)
POSTURE_BONUS = 0.05  # an affordance whose posture the clause states is preferred by this
GENERATED_PENALTY = 0.02  # a declared phrase beats a template text of another affordance on a tie
MARGIN = 0.03        # an affordance must beat the non-contact phrases by this
TIE = 0.01           # stated postures this close count as a tie
SPECIFICITY = ["riding", "lying", "kneeling", "squatting", "sitting", "leaning", "walking", "standing"]

STANDING_LIKE = ("standing", "squatting", "walking", "leaning")
# a body part resting "on" something -> the posture it carries
SUPPORT_POSTURE = {"buttocks": "sitting", "back": "lying", "upper_back": "lying", "belly": "lying", "chest": "lying",
                   "sole": "standing", "foot": "standing", "heel": "standing", "knee": "kneeling", "shin": "kneeling"}
SUPPORT_FAMILY = {"standing": "foot", "squatting": "foot", "walking": "foot", "leaning": "foot",
                  "sitting": "seat", "lying": None, "kneeling": "leg", "riding": "seat"}

# postures that do not contradict each other ("riding a recumbent bike, sitting")
COMPATIBLE_POSTURES = {frozenset(p) for p in (("riding", "sitting"), ("walking", "standing"), ("leaning", "standing"),
                                               ("leaning", "sitting"))}
POSTURE_VERB = {"standing": "stand", "sitting": "sit", "lying": "lie", "kneeling": "kneel", "squatting": "squat",
                "leaning": "lean", "walking": "walk", "riding": "ride"}
# a limb family's limb: "kneeling on one knee" leaves the whole leg to the pose score
LIMB = {"hand": "upper_limb", "arm": "upper_limb", "foot": "lower_limb", "leg": "lower_limb"}
# posecodes (by id prefix) that stand the body on its feet when the prompt states no posture ("a wide lunge to
# the left", "takes a deep bow"); postures that lift a foot ("standing on the left leg") are left out
POSECODE_POSTURES = (("side_lunge_", "standing"), ("lunging_", "standing"), ("bowing", "standing"),
                     ("deep_bow", "standing"))

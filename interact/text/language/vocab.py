"""Word lists prompt parsing embeds and matches against (by MiniLM similarity, not by lookup).

Each list gives a few ordinary phrasings per concept; a prompt's words only have to come near
one of them in embedding space, so unlisted synonyms ("perched", "bicycle", "keyboard") still
land. Rules (sides, counts, negation) use the small closed word sets at the end.
"""

from __future__ import annotations

from interact.text import words

# base body part (a name in parts_vocab.SIDED / CENTRAL / COMPOUND) -> (singular phrasings, plural phrasings)
BODY_WORDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "hand": (("hand",), ("hands",)),
    "palm": (("palm", "flat hand"), ("palms", "flat hands")),
    "fingers": (("finger", "knuckle"), ("fingers", "knuckles")),
    "fingertips": (("fingertip",), ("fingertips", "tips of the fingers")),
    "thumb": (("thumb",), ("thumbs",)),
    "wrist": (("wrist",), ("wrists",)),
    "forearm": (("forearm",), ("forearms",)),
    "elbow": (("elbow",), ("elbows",)),
    "upper_arm": (("upper arm",), ("upper arms",)),
    "arm": (("arm",), ("arms",)),
    "shoulder": (("shoulder",), ("shoulders",)),
    "thigh": (("thigh",), ("thighs",)),
    "knee": (("knee", "kneecap"), ("knees", "kneecaps")),
    "shin": (("shin",), ("shins",)),
    "leg": (("leg",), ("legs",)),
    "foot": (("foot", "ankle"), ("feet", "ankles")),
    "sole": (("sole", "sole of the foot"), ("soles", "soles of the feet")),
    "heel": (("heel",), ("heels",)),
    "toes": (("toe",), ("toes",)),
    "head": (("head", "scalp"), ()),
    "forehead": (("forehead", "brow"), ()),
    "eyes": (("eye",), ("eyes",)),
    "ear": (("ear",), ("ears",)),
    "mouth": (("mouth", "lips"), ()),
    "chin": (("chin",), ()),
    "face": (("face", "cheek", "nose"), ("cheeks",)),
    "neck": (("neck",), ()),
    "chest": (("chest", "heart", "breastbone"), ()),
    "belly": (("belly", "stomach", "tummy", "abdomen"), ()),
    "back": (("back",), ()),
    "upper_back": (("upper back",), ()),
    "lower_back": (("lower back",), ()),
    "pelvis": (("pelvis",), ("hips",)),
    "buttocks": (("buttocks", "bottom", "butt", "backside"), ()),
}

# posture (interact.scene.affordance.POSTURES) -> phrasings
POSTURE_WORDS: dict[str, tuple[str, ...]] = {
    "standing": ("standing", "standing up", "standing upright", "on his feet"),
    "sitting": ("sitting", "sitting down", "seated", "sitting on a seat"),
    "lying": ("lying", "lying down", "reclining", "resting", "lying on the back"),
    "kneeling": ("kneeling", "on his knees", "kneeling down"),
    "squatting": ("squatting", "crouching", "squatting down"),
    "leaning": ("leaning", "leaning on", "leaning against"),
    "walking": ("walking", "strolling", "taking a step"),
    "riding": ("riding", "cycling", "riding a vehicle"),
}

# whole-body poses that are none of POSTURES: they keep a clause from reading as the nearest posture
OTHER_POSES = ("on all fours", "crawling", "doing a t-pose", "doing a handstand", "doing a cartwheel",
               "lunging forward", "bending over", "jumping in the air", "doing a push-up")

# alternative names for scene object types (matched by embedding too; these only help the floor,
# whose everyday name "ground" MiniLM does not put near "floor")
OBJECT_ALIASES = {
    "floor": ("ground",), "sofa": ("couch", "settee"), "bike": ("bicycle", "cycle"),
    "recumbent_bike": ("exercise bike", "stationary bike", "bicycle"), "boat": ("canoe", "kayak", "rowing boat"),
    "bridge": ("footbridge",), "piano_bench": ("piano stool",), "table": ("coffee table",),
}

# alternative names for object parts (by bare part name), used where the object has that part
PART_ALIASES = {"shaft": ("paddle", "oar"), "keys": ("keyboard",), "deck": ("walkway",)}

# things a prompt may name that a scene may lack: a hit here, far from every scene object, warns
COMMON_OBJECTS = (
    "chair", "stool", "armchair", "sofa", "couch", "bed", "mattress", "pillow", "table", "desk",
    "bench", "piano", "keyboard", "guitar", "violin", "drum", "bike", "bicycle", "motorbike",
    "horse", "car", "boat", "canoe", "kayak", "paddle", "oar", "bridge", "railing", "stairs",
    "ladder", "wall", "door", "window", "shelf", "cupboard", "fridge", "oven", "sink", "bathtub",
    "toilet", "shower", "computer", "laptop", "phone", "book", "cup", "bottle", "ball", "box", "camera", "mug",
    "bag", "umbrella", "tree", "rock", "river", "sea", "pool", "grass", "sand", "treadmill",
    "swing", "hammock", "skateboard", "surfboard", "tent", "fence", "pole", "rope", "dog", "cat",
)

# actions with an object that do not touch it: when one of these fits a clause best, no relation
NON_CONTACT_TEMPLATES = (
    "looking at the {}", "watching the {}", "pointing at the {}", "walking towards the {}",
    "standing next to the {}", "standing near the {}", "standing in front of the {}",
    "away from the {}", "facing the {}",
)

# relation kinds: prototypes for an embedding vote on a clause's verb ("on" is the default)
KIND_WORDS = {
    "gripping": ("gripping", "holding", "grasping", "grabbing", "clutching"),
    "touching": ("touching", "tapping", "brushing"),
    "against": ("against", "pressed against", "leaning against"),
}

# hand-held things: named in a prompt, they are props the hands hold, never scene objects to find
PROPS = frozenset({"phone", "cup", "mug", "glass", "bottle", "ball", "book", "camera", "umbrella", "bag", "pen",
                   "racket", "bat", "sword", "microphone", "flag", "newspaper", "map", "box", "rope", "bow",
                   "frisbee", "baton", "torch", "flashlight", "coffee", "drink", "sandwich", "apple", "toothbrush"})

# closed word sets for rules
# a preposition before an object: contact ("on the bridge") or only a place ("at the piano", "next to ...")
CONTACT_PREPOSITIONS = frozenset({"on", "onto", "upon", "in", "into", "inside", "across", "over", "along",
                                  "atop", "through", "against", "astride"})
# "the foot lifted off the ground", "hands clear of the table": the body part is kept from the object
APART = frozenset({"away", "off", "clear"})   # "hands away from the face": kept apart
SEPARATING_PREPOSITIONS = APART | {"above"}
LOCATIVE_PREPOSITIONS = frozenset({"at", "by", "near", "beside", "next", "front", "behind", "facing", "towards",
                                   "toward", "to", "from", "past", "around", "under", "below", "beneath", "opposite"})
# "lying face down", "belly up": a trunk part with one of these words says which way the body faces
ORIENTED_PARTS = frozenset({"face", "chest", "belly", "back"})
ORIENTATION_WORDS = frozenset({"down", "up", "downward", "downwards", "upward", "upwards"})
# "leaning back", "sits back": "back" right after one of these (or any -ing verb) is an adverb
POSTURE_VERBS = frozenset("lean leans leaned leant sit sits sat lie lies lay recline reclines".split())
# "on foot", "by hand", "in hand": a bare singular body word after one of these is an idiom
IDIOM_PREPOSITIONS = frozenset({"on", "by", "in", "at"})
SIDE_LEFT = frozenset({"left"})
SIDE_RIGHT = frozenset({"right"})
BOTH = frozenset({"both", "two", "all"})
ONE = frozenset({"one", "a", "single", "either", "an"})
NEGATION = words.NEGATION
STOPWORDS = frozenset(
    "a an the his her their its my your our one both two all left right of on onto upon in into at to "
    "over under above below with by from and or while is are be being he she they it person man woman "
    "someone somebody this that these those each either other up down flat firmly just".split()
)

# what pose descriptions sound like (with POSTURE_WORDS): a clause near one of these, naming no
# object, goes to the pose-text score rather than to `unknown`
POSE_REFERENCE = (
    "raising the arms", "arms spread wide", "arms crossed", "hands on the hips", "bending forward",
    "bending the knees", "legs apart", "legs crossed", "one leg raised", "pointing forward",
    "waving a hand", "reaching up", "stretching", "jumping", "dancing", "turning the head",
    "looking to the left", "looking up", "head down", "leaning back", "twisting the torso",
    "lunging forward", "on all fours", "doing a t-pose", "balancing on one leg", "kicking",
)

"""Word lists that pose meaning (`text.pose`) and language (`text.language`) both read."""

# words that negate what follows ("not touching the face", "without the hands"); a word ending in
# "n't" negates too (`negates`)
NEGATION = frozenset({"not", "no", "never", "without", "nor", "neither"})


def negates(word: str) -> bool:
    """A negating word: one of NEGATION, or a word ending in "n't" ("doesn't")."""
    return word in NEGATION or word.endswith("n't")

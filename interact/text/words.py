"""Word lists that pose meaning (`text.pose`) and language (`text.language`) both read."""

# words that negate what follows ("not touching the face", "without the hands"); a word ending in
# "n't" negates too, wherever a reader checks for it
NEGATION = frozenset({"not", "no", "never", "without", "nor", "neither"})

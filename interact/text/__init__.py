"""Text: the offline sentence encoder (`text.encoder`), pose meaning (`text.pose`: posecodes,
postures, captions, scores, alignment) and language (`text.language`: word lists, clauses, the
parser into an intent), in that order: language reads pose meaning, never the reverse.

Exports resolve lazily (PEP 562), so `import interact.text` imports neither torch nor the model.
"""

from interact import lazy_exports

# public name -> module that defines it (add entries here)
_EXPORTS = {
    "TextEncoder": "interact.text.encoder",
    "encode": "interact.text.encoder",
    "get_encoder": "interact.text.encoder",
    "Intent": "interact.text.language.intent",
    "Relation": "interact.text.language.intent",
    "parse": "interact.text.language.parse",
    "TextScore": "interact.text.pose.score",
    "SelectedPosecode": "interact.text.pose.score",
    "caption": "interact.text.pose.captioner",
    "describe": "interact.text.pose.captioner",
    "AlignmentModel": "interact.text.pose.alignment",
}

__all__ = sorted(_EXPORTS)


__getattr__ = lazy_exports(__name__, _EXPORTS)


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))

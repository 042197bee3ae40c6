"""Language: the offline sentence encoder, word lists, clauses and the parser (prompt -> Intent)."""

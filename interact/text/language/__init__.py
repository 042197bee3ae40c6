"""Language: word lists, clauses and the parser (prompt -> Intent)."""

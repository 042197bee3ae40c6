# The two commands a new user needs: `make demo` and `make test`. Both set everything up first.
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
OUT    ?= out/demo

.PHONY: setup demo test bench clean

$(STAMP): pyproject.toml tools/setup.sh
	bash tools/setup.sh
	@touch $(STAMP)

setup: $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/interact optimise --text "sitting and playing piano, hands on piano keys, feet flat on the ground" \
		--scene piano_room --out $(OUT) --overwrite

test: $(STAMP)
	INTERACT_REQUIRE_WINDOW=1 $(PY) -m pytest -q

bench: $(STAMP)
	$(PY) benchmarks/run_all.py

clean:
	rm -rf out .pytest_cache

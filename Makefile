# The two set-up commands of the README. Each creates .venv when it is missing and installs the
# project into it, so that a fresh machine with Python 3.11 and pip needs nothing else.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
DEMO_OUT ?= out

.PHONY: demo test lint urdf clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/synergy-kin hands

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q

urdf: $(STAMP)
	$(BIN)/python scripts/build_urdf.py

clean:
	rm -rf $(VENV) $(DEMO_OUT) .pytest_cache

# The two set-up commands of the README. Each creates .venv when it is missing and installs the
# project into it, so that a fresh machine with Python 3.11 and pip needs nothing else.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
DEMO_OUT ?= out

.PHONY: demo test urdf clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

# The main job: the default synergies of the paradigmatic hand mapped onto the modular hand and the
# Allegro hand (virtual ellipsoid, damped least squares), each with its browser view.
demo: $(STAMP)
	$(BIN)/synergy-kin map --robot modular --zdot 1.0,0.5 --duration 1 --out $(DEMO_OUT)/modular \
		--html $(DEMO_OUT)/modular.html
	$(BIN)/synergy-kin map --robot allegro_right --zdot 1.0,0.5 --duration 1 \
		--out $(DEMO_OUT)/allegro_right --html $(DEMO_OUT)/allegro_right.html

# The suite on two processes (CI's two cores), each test file whole on one of them, so that a
# file's shared set-up (a wheel, a reference run, the video's detection) is made once.
test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/mypy
	$(BIN)/python -m pytest -q -n 2 --dist loadfile

urdf: $(STAMP)
	$(BIN)/python scripts/build_urdf.py

clean:
	rm -rf $(VENV) $(DEMO_OUT) .pytest_cache

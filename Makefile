# Two commands do everything on a fresh machine: `make demo` and `make test`.
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
BOX ?= CantiBoxLeft
DESIGN ?= fixtures/designs/$(BOX).json
DURATIONS ?= fixtures/durations/$(BOX).json
OUT ?= out/demo
RB := $(VENV)/bin/robarch

.PHONY: demo test setup bench clean lint fuzz

$(PY):
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

# An editable install compiles no byte code (a wheel install does); compiling it
# here saves every `robarch` run ~40 ms of start-up (see docs/planner.md).
$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[test,chart,viewer,lint]'
	$(PY) -m compileall -q robarch cli
	touch $(STAMP)

setup: $(STAMP)

# The main job on the built-in design: PDDL for E01-E06, a symbolic E05 plan and a
# geometry-certified E06 plan priced with measured durations, the comparison
# with the flowchart, and the robot programs.
demo: $(STAMP)
	$(RB) generate $(DESIGN) --experiment all --out $(OUT)/pddl
	$(RB) plan $(DESIGN) --experiment E05 --costs $(DURATIONS) --out $(OUT)/E05.plan
	$(RB) plan $(DESIGN) --experiment E06 --costs $(DURATIONS) --out $(OUT)/E06.json
	$(RB) compare $(DESIGN) --durations $(DURATIONS) --plan $(OUT)/E05.plan --plan $(OUT)/E06.json
	$(RB) export $(OUT)/E06.json --format report --out $(OUT)/report
	$(RB) export $(OUT)/E06.json --format rapid --out $(OUT)/rapid

test: $(STAMP)
	$(PY) -m pytest -q

# The fuzz tests of tests/fuzz/ with FUZZ_SCALE times the examples `make test` runs (fresh
# random cases each run; docs/fuzzing.md has the figures of a run and what it found)
FUZZ_SCALE ?= 20
fuzz: $(STAMP)
	ROBARCH_FUZZ=1 ROBARCH_FUZZ_SCALE=$(FUZZ_SCALE) $(PY) -m pytest tests/fuzz -q -p no:cacheprovider --durations=0

# ruff (pyflakes rules) and mypy, configured in pyproject.toml; .ci/run calls it
lint: $(STAMP)
	$(PY) -m ruff check robarch cli tests bench
	$(PY) -m mypy

bench: $(STAMP)
	$(PY) bench/symbolic.py

clean:
	rm -rf out build *.egg-info .pytest_cache

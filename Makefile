# Two commands do everything on a fresh machine with Python 3.11 and make:
#   make reproduce   execute every notebook in place, write results/claims, REPRODUCTION.md, build/
#   make test        pytest on tests/ and pytest --nbval on notebooks/ (one pytest run)
# Both create .venv from the pinned requirements.txt if it is absent.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
NOTEBOOKS := $(sort $(wildcard notebooks/*.ipynb))

.PHONY: reproduce test lab venv clean benchmark

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $(STAMP)

reproduce: $(STAMP)
	rm -rf build/figures
	BUMPLIB_WRITE_RESULTS=1 \
	  $(BIN)/jupyter nbconvert --to notebook --execute --inplace \
	  --ExecutePreprocessor.timeout=600 --ExecutePreprocessor.record_timing=False $(NOTEBOOKS)
	$(BIN)/python scripts/strip_execution_metadata.py $(NOTEBOOKS)
	$(BIN)/python -c "from bumplib.ledger import write_report; print('wrote', write_report())"

test: $(STAMP)
	$(BIN)/python -m pytest

# both benchmarks run; the target fails if either misses a target
benchmark: $(STAMP)
	$(BIN)/python benchmarks/simulate.py; s=$$?; \
	  $(BIN)/python benchmarks/read_recording.py; r=$$?; test $$s -eq 0 && test $$r -eq 0

lab: $(STAMP)
	$(BIN)/jupyter lab --ip=127.0.0.1 --no-browser --notebook-dir=notebooks

clean:
	rm -rf build .pytest_cache .hypothesis

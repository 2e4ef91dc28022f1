# Two commands do everything on a fresh machine with Python 3.11-3.13 and make:
#   make reproduce   execute every notebook in place, write results/claims, REPRODUCTION.md, build/
#   make test        pytest on tests/ and pytest --nbval on notebooks/ (one pytest run)
# Both create .venv from the pinned requirements.txt (and the pinned [cluster] extra of
# pyproject.toml, Dask) if it is absent.
# Another interpreter: make test PYTHON=python3.13 VENV=.venv-3.13
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
NOTEBOOKS := $(sort $(wildcard notebooks/*.ipynb))

.PHONY: reproduce sync test lint test-portable test-kernel test-pythons lab venv clean benchmark

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet -e '.[cluster]'
	touch $(STAMP)

# notebooks/<name>.md (MyST text, the form to review and edit) <-> notebooks/<name>.ipynb
# (with the outputs nbval compares): the newer of each pair updates the other, outputs kept
sync: $(STAMP)
	$(BIN)/jupytext --sync --quiet $(NOTEBOOKS)

reproduce: sync
	rm -rf build/figures
	BUMPLIB_WRITE_RESULTS=1 \
	  $(BIN)/jupyter nbconvert --to notebook --execute --inplace \
	  --ExecutePreprocessor.timeout=600 --ExecutePreprocessor.record_timing=False $(NOTEBOOKS)
	$(BIN)/python scripts/strip_execution_metadata.py $(NOTEBOOKS)
	$(BIN)/jupytext --sync --quiet $(NOTEBOOKS)
	$(BIN)/python -c "from bumplib.ledger import write_report; print('wrote', write_report())"

test: $(STAMP)
	$(BIN)/python -m pytest

# pyflakes, pycodestyle and import order (configured in pyproject.toml [tool.ruff])
lint: $(STAMP)
	$(BIN)/ruff check .

# the whole suite under several BLAS kernels / CPU feature sets / thread counts, in a fresh
# venv set up by the README's pip route (scripts/portable.py says which ran, which were skipped)
test-portable: $(STAMP)
	$(BIN)/python scripts/portable.py --python $(PYTHON)

# one numeric environment in the existing venv (CI: make test-kernel KERNEL=nehalem-sse)
KERNEL ?= nehalem-sse
test-kernel: $(STAMP)
	$(BIN)/python scripts/portable.py --venv $(VENV) --kernels $(KERNEL)

# the suite on every supported Python (each in a fresh pip-route venv)
PYTHONS ?= python3.11 python3.12 python3.13
test-pythons:
	set -e; for py in $(PYTHONS); do $$py scripts/portable.py --python $$py --kernels default; done

# both benchmarks run; the target fails if either misses a target
benchmark: $(STAMP)
	$(BIN)/python benchmarks/simulate.py; s=$$?; \
	  $(BIN)/python benchmarks/read_recording.py; r=$$?; test $$s -eq 0 && test $$r -eq 0

lab: $(STAMP)
	$(BIN)/jupyter lab --ip=127.0.0.1 --no-browser --notebook-dir=notebooks

clean:
	rm -rf build .pytest_cache .hypothesis

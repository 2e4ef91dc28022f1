# Two commands do everything on a fresh machine with Python 3.11-3.13 and make:
#   make reproduce   execute every notebook in place, write results/claims, REPRODUCTION.md, build/
#   make test        pytest on tests/ and pytest --nbval on notebooks/ (one pytest run)
#   make lab         JupyterLab at the repository root, with the primer open
#   make student     the student edition in build/student/ (solutions stubbed, outputs cleared)
# All create .venv from the pinned requirements.txt (and the pinned [cluster] extra of
# pyproject.toml, Dask) if it is absent.
# Another interpreter: make test PYTHON=python3.13 VENV=.venv-3.13
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
NOTEBOOKS := $(sort $(wildcard notebooks/*.ipynb))

.PHONY: reproduce sync test lint test-portable test-kernel test-kernel-ci test-pythons lab venv clean benchmark \
        student test-editions test-browser browser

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

# the suite on up to 4 processes (pytest-xdist; each notebook and each test file stays in one)
PYTEST_JOBS ?= -n auto --maxprocesses 4 --dist loadfile
test: $(STAMP)
	$(BIN)/python -m pytest $(PYTEST_JOBS)

# pyflakes, pycodestyle and import order (configured in pyproject.toml [tool.ruff])
lint: $(STAMP)
	$(BIN)/ruff check .

# the whole suite under several BLAS kernels / CPU feature sets / thread counts, in a fresh
# venv set up by the README's pip route (scripts/portable.py says which ran, which were skipped)
test-portable: $(STAMP)
	$(BIN)/python scripts/portable.py --python $(PYTHON) -- $(PYTEST_JOBS)

# one numeric environment in the existing venv: the whole suite, or SUITE; test-kernel-ci: the
# parts whose results can depend on the kernel (KERNEL_SUITE), what CI runs
KERNEL ?= nehalem-sse
SUITE  ?=
KERNEL_SUITE := notebooks tests/test_portability.py tests/test_ledger.py tests/test_scan.py \
        tests/test_sweep.py tests/test_quiet.py tests/test_simulate.py tests/test_properties.py
test-kernel: $(STAMP)
	$(BIN)/python scripts/portable.py --venv $(VENV) --kernels $(KERNEL) -- $(PYTEST_JOBS) $(SUITE)

test-kernel-ci: SUITE = $(KERNEL_SUITE)
test-kernel-ci: test-kernel

# the suite on every supported Python (each in a fresh pip-route venv)
PYTHONS ?= python3.11 python3.12 python3.13
test-pythons:
	set -e; for py in $(PYTHONS); do $$py scripts/portable.py --python $$py --kernels default -- $(PYTEST_JOBS); done

# both benchmarks run; the target fails if either misses a target
benchmark: $(STAMP)
	$(BIN)/python benchmarks/simulate.py; s=$$?; \
	  $(BIN)/python benchmarks/read_recording.py; r=$$?; test $$s -eq 0 && test $$r -eq 0

# at the repository root (README, data/, docs/ visible in the file browser), the primer open
lab: $(STAMP)
	$(BIN)/jupyter lab --ip=127.0.0.1 --no-browser --allow-root --ServerApp.root_dir=. \
	  --LabApp.default_url=/lab/tree/notebooks/00_primer_quarter_car.ipynb

# the student edition: cells tagged `solution` -> "# your answer here" + answer_… = ..., outputs
# cleared (bumplib/exercises/edition.py)
student: $(STAMP)
	$(BIN)/python -m bumplib.exercises.edition build/student

# the student edition (checkers: "not answered yet") and the try-it edition (every try-it number
# changed; checkers: "correct") executed end to end, two notebooks at a time (tests/test_editions.py)
test-editions: $(STAMP)
	BUMPLIB_EDITIONS=1 $(BIN)/python -m pytest tests/test_editions.py -p no:nbval -s -q \
	  -o addopts="-p no:cacheprovider"

# Debian's Chromium and chromedriver (apt, as CI runs as root); never a test tool's own browser
BROWSER := /usr/bin/chromium
DRIVER  := /usr/bin/chromedriver
browser:
	test -x $(BROWSER) -a -x $(DRIVER) || { \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver; }

# JupyterLab on 127.0.0.1 in a real browser: primer and a paper notebook run, errors, MathJax,
# figures, a slider of the bump explorer; screenshots in build/browser/ (tests/test_browser.py)
test-browser: $(STAMP) browser
	BUMPLIB_BROWSER=1 $(BIN)/python -m pytest tests/test_browser.py -p no:nbval -s -q \
	  -o addopts="-p no:cacheprovider"

clean:
	rm -rf build .pytest_cache .hypothesis

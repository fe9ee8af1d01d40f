# pipechain: make serve | make test | make test-fast | make check | make bench | make openapi
PY      := .venv/bin/python
VENV_OK := .venv/.installed
export PYTHONHASHSEED := 0
# the bytecode of the project's modules and pytest's rewritten test modules are kept
# between runs (in __pycache__, ignored by git): where the environment sets
# PYTHONDONTWRITEBYTECODE, every run, every xdist worker and every process a test starts
# compiled them again (pytest's assertion rewriting of every test module: about 3 s of
# each worker's collection)
KEEP_BYTECODE := PYTHONDONTWRITEBYTECODE=

.PHONY: setup serve test test-fast check lint types imports bench openapi docs lock clean browser

$(VENV_OK): pyproject.toml constraints.txt
	python3 -m venv .venv
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -c constraints.txt -e '.[test,dev,plot,dask,cvc5,fast]'
	touch $(VENV_OK)

setup: $(VENV_OK)

serve: $(VENV_OK)
	$(PY) -m cli serve --host 127.0.0.1 --port $${PORT:-8000}

# the viewer test drives Debian's chromium; install it when it is missing (root, as in CI)
browser:
	@command -v chromium >/dev/null 2>&1 || { apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; }

# two pytest-xdist workers share the modules out (a module stays on one worker, so its
# module fixtures and servers are built once; the modules that run the claims catalogue
# are one scope, handed out first: tests/conftest.py); each worker collects every module
# (the schemathesis module builds an operation's test when it runs, not at collection)
test: $(VENV_OK) browser
	$(KEEP_BYTECODE) $(PY) -m pytest -n 2 --dist loadscope

# no processes spawned (service workers, CLI subprocesses, schemathesis, the viewer, Dask)
# and nothing slow: the tests marked `processes` or `slow` are left to `make test`, and the
# property tests draw a tenth of their examples (tests/budget.py); the schemathesis module
# (all of it starts service workers) is left out whole, and so is the schemathesis pytest
# plugin (importing both is about 1.5 s of each worker's start);
# two pytest-xdist workers share the modules out (a module stays on one worker, so its
# module fixtures are built once; the claims catalogue's modules are one scope, handed
# out first, so the catalogue is computed once: tests/conftest.py)
test-fast: $(VENV_OK)
	PIPECHAIN_TEST_FAST=1 $(KEEP_BYTECODE) $(PY) -m pytest -m "not processes and not slow" \
	  -n 2 --dist loadscope -p no:schemathesis --ignore=tests/integration/test_service_schemathesis.py

lint: $(VENV_OK)
	$(PY) -m ruff check cli solver sweeps service proofs_check certcheck tests bench

types: $(VENV_OK)
	$(PY) -m mypy solver sweeps proofs_check service cli certcheck

# the layer contract of pyproject.toml ([tool.importlinter])
imports: $(VENV_OK)
	.venv/bin/lint-imports

check: lint types imports test

bench: $(VENV_OK)
	$(PY) -m bench

openapi: $(VENV_OK)
	$(PY) -m service.openapi > openapi.json

docs: $(VENV_OK)
	$(PY) -m proofs_check --markdown docs/claims.md

# constraints.txt: every package of a fresh venv with every extra, pinned
lock:
	rm -rf .venv-lock && python3 -m venv .venv-lock
	.venv-lock/bin/python -m pip install --quiet --upgrade pip
	.venv-lock/bin/python -m pip install --quiet -e '.[test,dev,plot,dask,cvc5,fast]'
	{ echo "# The full lock: pip freeze of a fresh venv with every extra (make lock regenerates it)."; \
	  .venv-lock/bin/python -m pip freeze --exclude-editable; } > constraints.txt
	rm -rf .venv-lock

clean:
	rm -rf .venv .pytest_cache .mypy_cache .ruff_cache .hypothesis

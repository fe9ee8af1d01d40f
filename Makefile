# pipechain: make serve | make test | make check | make bench | make openapi
PY      := .venv/bin/python
VENV_OK := .venv/.installed
export PYTHONHASHSEED := 0

.PHONY: setup serve test check lint types bench openapi docs clean browser

$(VENV_OK): pyproject.toml constraints.txt
	python3 -m venv .venv
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -c constraints.txt -e '.[test,cvc5]'
	touch $(VENV_OK)

setup: $(VENV_OK)

serve: $(VENV_OK)
	$(PY) -m solver.cli serve --host 127.0.0.1 --port $${PORT:-8000}

# the viewer test drives Debian's chromium; install it when it is missing (root, as in CI)
browser:
	@command -v chromium >/dev/null 2>&1 || { apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; }

test: $(VENV_OK) browser
	$(PY) -m pytest

lint: $(VENV_OK)
	$(PY) -m ruff check solver service proofs_check tests bench

types: $(VENV_OK)
	$(PY) -m mypy solver service

check: lint types test

bench: $(VENV_OK)
	$(PY) -m bench

openapi: $(VENV_OK)
	$(PY) -m service.openapi > openapi.json

docs: $(VENV_OK)
	$(PY) -m proofs_check --markdown docs/claims.md

clean:
	rm -rf .venv .pytest_cache .mypy_cache .ruff_cache .hypothesis

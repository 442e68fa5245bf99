# subdivcheck: `make verify` derives, checks and reports; `make test` runs the whole suite,
# `make test-fast` the tests that need neither Sage nor TeX.
# Every step is usable alone: setup, derive (Sage), check (no Sage), report (TeX), reproduce.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := verify

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
LAUNCHER := $(VENV)/bin/subdivcheck
export DOT_SAGE := $(CURDIR)/.sage
export PYTHONPATH := $(CURDIR)/checks
export SOURCE_DATE_EPOCH := 946684800
export FORCE_SOURCE_DATE := 1

PAPERS := huang2006 sun_qi2023
TEX_PACKAGES := latexmk texlive-latex-base texlive-latex-recommended texlive-latex-extra \
  texlive-fonts-recommended texlive-pictures texlive-science latex-cjk-chinese \
  latex-cjk-chinese-arphic-gbsn00lp poppler-utils

PROVER := $(shell find sage -name '*.py' -o -name '*.sage' | grep -v '\.sage\.py$$' | sort)
CHECKER := $(shell find checks/subdivcheck -name '*.py' | sort)
TRANSCRIPTIONS := $(wildcard checks/papers/*.toml)
PROOFS = $(shell find proofs -name '*.json' 2>/dev/null | sort)

.PHONY: verify setup tex derive check report reproduce test test-sage test-others test-fast clean FORCE

verify: setup tex build/report.pdf

setup: $(STAMP) $(LAUNCHER)

# The venv comes from the hash-locked requirements only (no resolution at install time).
$(STAMP): requirements.lock
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@$(PY) -m pip install --quiet --disable-pip-version-check --require-hashes --no-deps -r requirements.lock
	@touch $@

# The `subdivcheck` command (analyze / check) in the venv: a launcher for subdivcheck.cli.
$(LAUNCHER): $(STAMP)
	@printf '%s\n' '#!/bin/sh' '# subdivcheck analyze|check (written by make setup)' \
	  'export DOT_SAGE="$${DOT_SAGE:-$(CURDIR)/.sage}"' \
	  'export PYTHONPATH="$(CURDIR)/checks$${PYTHONPATH:+:$$PYTHONPATH}"' \
	  'exec "$(CURDIR)/$(PY)" -m subdivcheck.cli "$$@"' > $@
	@chmod +x $@

# TeX from Debian's packages; installed here only when we are root on a Debian-like system.
tex:
	@if ! command -v latexmk >/dev/null; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "installing TeX: $(TEX_PACKAGES)"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(TEX_PACKAGES) >/dev/null; \
	  else \
	    echo "latexmk is missing: install (Debian) $(TEX_PACKAGES)" >&2; exit 1; \
	  fi; \
	fi

# The commands of the three stages; the phony targets run them at once, the file targets only
# when an input changed (so a second `make verify` with nothing changed redoes nothing).
# The papers are derived in parallel (one process each); the stage fails if either fails.
derive_into = status=0; pids=(); \
  for paper in $(PAPERS); do $(PY) sage/sagerun.py sage/$$paper.sage $(1) & pids+=($$!); done; \
  for pid in "$${pids[@]}"; do wait $$pid || status=1; done; exit $$status
DERIVE = $(call derive_into,proofs)
CHECK = $(PY) -m subdivcheck.run --papers checks/papers --proofs proofs --out build/verdicts.json
REPORT = $(PY) -m subdivcheck.report build/verdicts.json build --proofs proofs

derive: $(STAMP)
	@$(DERIVE)
	@mkdir -p build && touch build/derive.stamp

check: $(STAMP)
	@$(CHECK)

report: $(STAMP) tex
	@$(REPORT)

build/derive.stamp: $(STAMP) $(PROVER) $(TRANSCRIPTIONS)
	@$(DERIVE)
	@mkdir -p build && touch $@

# A verdicts file without the full run's marker (a `--only` run told to write there) is never
# taken for the result: it is checked again.
VERDICTS_COMPLETE := $(shell grep -qsE '^ "complete": true,?$$' build/verdicts.json && echo yes)

build/verdicts.json: build/derive.stamp $(CHECKER) $(TRANSCRIPTIONS) $(PROOFS) $(if $(VERDICTS_COMPLETE),,FORCE)
	@$(CHECK)

FORCE:

REPORT_SOURCES := $(wildcard checks/subdivcheck/report*.py) checks/subdivcheck/figures.py \
  $(shell find paper -type f | sort)

build/report.pdf: build/verdicts.json $(REPORT_SOURCES) $(PROOFS)
	@$(REPORT)

# Re-derive into a temporary folder; fail if one byte differs from the committed proofs/
# (on success proofs/ is the derivation of the current sources, so `verify` need not derive again).
reproduce: $(STAMP)
	@tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	( $(call derive_into,"$$tmp") ) && \
	diff -r proofs "$$tmp" && echo "reproduce: proofs/ re-derived byte for byte" && \
	mkdir -p build && touch build/derive.stamp  # proofs/ are now known to be the current derivation

# After `reproduce`, two processes, one per core: the tests needing Sage (they read only proofs/)
# beside `verify` and then all the other tests (which use its build/).
test: setup tex
	@$(MAKE) --no-print-directory reproduce
	@$(MAKE) --no-print-directory -j2 test-sage test-others

# The tests needing Sage; their output (build/test-sage.log) is printed when they end.
test-sage: $(STAMP)
	@mkdir -p build; status=0; \
	$(PY) -m pytest -q -p no:cacheprovider -m sage checks/tests > build/test-sage.log 2>&1 || status=1; \
	printf '\nthe tests needing Sage:\n'; cat build/test-sage.log; exit $$status

test-others: verify
	@$(PY) -m pytest -q -m 'not sage' checks/tests

# The checker and the report's pure functions: no Sage, no TeX, no sweep (markers in pytest.ini).
test-fast: $(STAMP)
	@$(PY) -m pytest -q -m 'not sage and not tex and not slow' checks/tests

clean:
	@rm -rf build .sage

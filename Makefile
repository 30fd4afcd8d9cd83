# The two commands of the README: `make replicate` and `make test`.
# Both create .venv from nothing (python3 -m venv) and install the pinned versions of constraints.txt.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-$(shell cat constraints.txt requirements.txt | cksum | cut -d' ' -f1)

.PHONY: replicate test figures symbolic report bench campaign clean venv

venv: $(STAMP)

$(STAMP): constraints.txt requirements.txt
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt -c constraints.txt
	@rm -f $(VENV)/.installed-*
	@touch $@

replicate: $(STAMP)
	$(PY) -m replication replicate

test: $(STAMP)
	$(PY) -m pytest

figures: $(STAMP)
	$(PY) -m replication replicate --stage figures

symbolic: $(STAMP)
	$(PY) -m symbolic

report: $(STAMP)
	$(PY) -m replication replicate --stage report

bench: $(STAMP)
	$(PY) -m replication.simulate.bench

campaign: $(STAMP)
	HYPOTHESIS_PROFILE=campaign $(PY) -m pytest

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

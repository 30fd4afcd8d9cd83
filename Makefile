# The two commands of the README: `make replicate` and `make test`.
# Both create .venv (python3 -m venv), install the pinned versions of constraints.txt and this
# package itself (editable, so `import replication` works from any directory).
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip install --quiet --disable-pip-version-check
# small dense matrices are far faster (and thread-count independent) with single-threaded BLAS
export OPENBLAS_NUM_THREADS ?= 1
export OMP_NUM_THREADS ?= 1
STAMP  := $(VENV)/.installed-$(shell cat constraints.txt requirements.txt pyproject.toml | cksum | cut -d' ' -f1)

# the test runs: TEST_JOBS worker processes (pytest-xdist; tests sharing an expensive fixture go to one
# worker, see tests/conftest.py) and the 15 slowest tests listed at the end
TEST_JOBS ?= 2
PYTEST := $(PY) -m pytest -n $(TEST_JOBS) --dist loadgroup --durations=15

.PHONY: replicate test test-all mutants figures symbolic report bench campaign campaign-tests install-check clean venv

venv: $(STAMP)

$(STAMP): constraints.txt requirements.txt pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@$(PIP) -r requirements.txt -c constraints.txt
	@$(PIP) --no-deps --no-build-isolation -e .
	@rm -f $(VENV)/.installed-*
	@touch $@

replicate: $(STAMP)
	$(PY) -m replication replicate

# the fast tier: every module, without the tests marked slow (about 3 minutes on 2 cores)
test: $(STAMP)
	$(PYTEST) -m "not slow" $(PYTEST_ARGS)

# everything: the fast tier and the slow end-to-end runs (whole replicate, the CLI as a process)
test-all: $(STAMP)
	$(PYTEST) $(PYTEST_ARGS)

# hand-made mutants (a loosened verify() gate, a 1000x looser rank tolerance, swapped verdicts), each
# applied in a temporary copy: `make test` must fail on every one (tests/mutants.py; CI does not run it)
mutants: $(STAMP)
	$(PY) tests/mutants.py

# ruff (pinned in constraints.txt) with the rules and line length of pyproject.toml's [tool.ruff].
# Until issue 19's final whole-tree pass (ruff format, ruff check --fix, then the long strings by hand),
# LINT_DEFERRED rules are not enforced and the format is not checked; that pass sets LINT_DEFERRED to
# nothing and LINT_FORMAT to yes (`make lint LINT_DEFERRED= LINT_FORMAT=yes` shows what it has left).
LINT_DEFERRED ?= E501,E702
LINT_FORMAT ?= yes
.PHONY: lint
lint: $(STAMP)
	$(PY) -m ruff check $(if $(LINT_DEFERRED),--ignore $(LINT_DEFERRED))
	$(if $(filter yes,$(LINT_FORMAT)),$(PY) -m ruff format --check)

figures: $(STAMP)
	$(PY) -m replication replicate --stage figures

symbolic: $(STAMP)
	$(PY) -m symbolic

report: $(STAMP)
	$(PY) -m replication replicate --stage report

bench: $(STAMP)
	$(PY) -m replication.bench

# the counted campaign: every "iff" and special case on many seeded systems -> CAMPAIGN.json,
# then REPORT.md again, whose "Campaign" section shows those counts (commit both)
# SCHEDULER=tcp://host:8786 runs it on that Dask cluster (pip install .[distributed] there too),
# otherwise CAMPAIGN_JOBS worker processes here; CAMPAIGN.json is the same either way
CAMPAIGN_JOBS ?= 2
campaign: $(STAMP)
	$(PY) -m replication.campaign $(if $(SCHEDULER),--scheduler $(SCHEDULER),--jobs $(CAMPAIGN_JOBS))
	$(PY) -m replication replicate --stage report

# the property tests with the exploring profile (many examples, not derandomized; long)
campaign-tests: $(STAMP)
	HYPOTHESIS_PROFILE=campaign $(PYTEST) tests/test_properties.py tests/test_properties_special.py tests/test_cli_fuzz.py

# `pip install .` into a fresh virtual environment (dependencies from the package index,
# pinned by constraints.txt), then `python -m replication replicate --out DIR` from another
# directory: the installed package must work without this checkout.
install-check:
	@d=$$(mktemp -d) && trap 'rm -rf "$$d"' EXIT && \
	$(PYTHON) -m venv "$$d/venv" && \
	"$$d/venv/bin/python" -m pip install --quiet --disable-pip-version-check -c constraints.txt . && \
	cd "$$d" && "$$d/venv/bin/python" -m replication replicate --out "$$d/out" 2>"$$d/log" && \
	test -s "$$d/out/REPORT.md" && test -s "$$d/out/report/ch4.md" && ls "$$d/out/figures/pdf/"*.pdf >/dev/null && \
	"$$d/venv/bin/python" -c "import replication, sys; sys.exit(0 if 'site-packages' in replication.__file__ else 1)" && \
	echo "install-check: pip install . and replicate --out from another directory: OK"

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis *.egg-info
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

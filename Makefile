# powderbench: `make setup` installs and builds everything; `make test` runs the suite.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PB := $(VENV)/bin/powderbench

.PHONY: setup system venv openfoam test test-fast test-unit test-openfoam doctor validate explain clean

## setup: Debian packages, OpenFOAM source, Python venv, project solver and user library
setup: system venv openfoam
	@$(PB) doctor

system:
	@bash scripts/setup-system.sh

# The venv is rebuilt only when the pins or the project's metadata change.
venv: $(VENV)/.installed
$(VENV)/.installed: requirements.lock pyproject.toml
	@bash scripts/setup-venv.sh "$(PYTHON)"
	@touch $@

openfoam: system
	@bash scripts/build-openfoam.sh

## test: the whole suite, every engine's real runs included (readers and reports first, the
##   shared smoke runs, tests/compare last), then its 15 slowest tests; brings up what it needs
test: venv openfoam
	$(VENV)/bin/pytest -q --durations=15 tests

## test-fast: every test that starts no solver and needs no Slurm (markers in pyproject.toml),
##   in under 2 minutes; needs neither OpenFOAM, LIGGGHTS nor the project's build
test-fast: venv
	$(VENV)/bin/pytest -q -m "not solver and not cluster" tests

test-unit: venv
	$(VENV)/bin/pytest -q tests/unit

test-openfoam: venv openfoam
	$(VENV)/bin/pytest -q tests/openfoam

doctor validate explain: venv
	@$(PB) $@

## clean: remove builds and run outputs (not the downloaded source package)
clean:
	rm -rf build results reports

## compare: every scene through every engine (valid results reused), then reports/
##   make compare [FIDELITY=smoke|standard|fine] [FORCE=1] [JOBS=2] [NP=1]
FIDELITY ?= standard
JOBS ?= 2
NP ?= 1
FORCE_FLAG = $(if $(filter 1 yes true,$(FORCE)),--force)
.PHONY: compare report rebaseline stress
compare: venv openfoam
	@$(PB) compare --level $(FIDELITY) --jobs $(JOBS) --np $(NP) $(FORCE_FLAG)

## report: rewrite reports/ from the results as they are (no runs)
report: venv
	@$(PB) report --level $(FIDELITY)

## rebaseline: fresh smoke runs, then rewrite tests/compare/thresholds_smoke.toml (old | new printed)
rebaseline: venv openfoam
	@$(VENV)/bin/python -m powderbench.comparisons.thresholds rebaseline --jobs $(JOBS) $(FORCE_FLAG)

## stress: the stability matrix, every case (make test runs its fast part); reports/stability.{md,csv}
##   make stress [FORCE=1]
stress: venv openfoam
	@nice -n 10 $(PB) stress $(FORCE_FLAG)

## tradeoff: resolution ladders of the hopper, funnel and vibrated-bed scenes through both
##   engines (finished rungs reused), then reports/tradeoff.{html,md} and the GCI table
##   make tradeoff [JOBS=2] [FORCE=1]
.PHONY: tradeoff
tradeoff: venv openfoam
	@nice -n 10 $(PB) tradeoff --jobs $(JOBS) --np $(NP) $(FORCE_FLAG)

## archive: copy complete, current runs of results/ into the committed benchmarks/ (then
##   `git add benchmarks`); every level, or FIDELITY=... given on the command line
.PHONY: archive
archive: venv
	@$(PB) archive $(if $(filter command line,$(origin FIDELITY)),--level $(FIDELITY))

# Copyright 2026 The steer_feedback authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

# Two commands on a fresh clone (Python 3.10-3.13, nothing else; another
# interpreter than python3: make test PYTHON=python3.10):
#   make run    create .venv with rclpy Jazzy from PyPI (requirements.txt),
#               run the node
#   make test   add the test tools (requirements-test.txt), run the whole
#               suite (what .ci/run runs)
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
PARAMS ?= config/steer_feedback.yaml

# DDS stays on loopback (see README "Networking"); to open it for one run:
#   make run ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET
export ROS_AUTOMATIC_DISCOVERY_RANGE = LOCALHOST
# The package runs from the source tree inside the venv (no install, so
# that its 'node' executable does not shadow Node.js on PATH).
export PYTHONPATH := $(CURDIR)$(if $(PYTHONPATH),:$(PYTHONPATH))

.PHONY: run test venv bench clean coverage

venv: $(VENV)/.installed
ifeq ($(origin PYTHON),command line)
	@# An existing .venv of another interpreter would be used silently.
	@want=$$($(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])'); \
	have=$$($(PY) -c 'import sys; print("%d.%d" % sys.version_info[:2])'); \
	[ "$$want" = "$$have" ] || { echo "$(VENV) is Python $$have, not \
	$$want ($(PYTHON)): make clean first"; exit 1; }
endif

$(VENV)/.installed: requirements.txt
	@$(PYTHON) -c 'import sys; v = sys.version_info[:2]; \
	sys.exit(0 if (3, 10) <= v <= (3, 13) else \
	"steer_feedback needs Python 3.10-3.13 (rclpy wheels); got %d.%d" % v)'
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	touch $@

run: venv
	$(PY) -m steer_feedback.node --ros-args --params-file $(PARAMS)

test: venv $(VENV)/.test-installed
	$(PY) -m pytest test

# The tests' and linters' packages, on top of what the node needs.
$(VENV)/.test-installed: requirements-test.txt $(VENV)/.installed
	$(PY) -m pip install --quiet -r requirements-test.txt
	touch $@

clean:
	rm -rf $(VENV) build install log .pytest_cache

# docs/figures: Figs 7, 8, 9 of the paper and the w_Vlow comparison, and
# the tire at speed (tire, speeds, centring80, combined) and the steering
# system at the hand wheel (parking, weave, lanechange), from the shipped
# parameters (see docs/results.md); about a minute.
.PHONY: figures
FIGURES := fig7 fig8 fig9 wvlow tire speeds centring80 combined parking weave lanechange grip
figures: venv
	@for name in $(FIGURES); do \
	  $(PY) -m steer_feedback.plot --paper $$name \
	    -o docs/figures/$$name.png --params-file $(PARAMS) || exit 1; \
	done

# docs/parameters.md, docs/api.md and the results table of
# docs/performance.md, generated from the code and from
# bench/results/latest.json (after make bench); test/docs fails when a
# committed page is stale.
.PHONY: docs
docs: venv
	$(PY) docs/generate.py

# Benchmarks of issue 5, not tests (docs/performance.md): loop timing,
# latency, replay speed, accuracy; about 13 minutes.  BENCH_ARGS='--quick'
# for a smoke run; 'bench/profiling.py' for the profiler evidence.
BENCH_ARGS ?=
bench: venv $(VENV)/.bench-installed
	ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST $(PY) bench/run.py $(BENCH_ARGS)

$(VENV)/.bench-installed: bench/requirements.txt $(VENV)/.installed
	$(PY) -m pip install --quiet -r bench/requirements.txt
	touch $@

# The whole suite under coverage, with the node, the replays and the other
# command lines that the tests start as processes (.coveragerc): lines per
# module and the total.  Slower than make test; not part of it.
COVERAGE_DIR := build/coverage
coverage: venv $(VENV)/.test-installed
	rm -rf $(COVERAGE_DIR) && mkdir -p $(COVERAGE_DIR)
	COVERAGE_FILE=$(CURDIR)/$(COVERAGE_DIR)/.coverage $(PY) -m coverage run -m pytest test -q
	COVERAGE_FILE=$(CURDIR)/$(COVERAGE_DIR)/.coverage $(PY) -m coverage combine -q
	COVERAGE_FILE=$(CURDIR)/$(COVERAGE_DIR)/.coverage $(PY) -m coverage report

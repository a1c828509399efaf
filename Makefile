# knowbot: every target sets up what is missing first (Debian packages, .venv, the build), idempotently.
SHELL := /bin/bash
.DEFAULT_GOAL := help

APT_PACKAGES := build-essential cmake libpcl-dev libompl-dev libopencv-dev libeigen3-dev \
                swi-prolog-nox graphviz espeak-ng sox python3-venv python3-dev \
                sphinxtrain sphinxbase-utils pocketsphinx patch
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
BUILD  := build/py
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
SOURCES := $(shell find cpp bindings tests/cpp -type f 2>/dev/null) $(wildcard bench/*.cpp) CMakeLists.txt pyproject.toml
DEMO_MAP ?= ../shared/data/maps/thesis/dis-B1-2011-09-27.yaml
DEMO_WORLD ?= examples/dis-B1_world.yaml
DEMO_OUT ?= out/demo

.PHONY: help deps venv build demo test bench clean

help:
	@echo "make demo   set up what is missing, then run the demonstration"
	@echo "make test   set up what is missing, then run ctest and pytest"
	@echo "make bench  set up what is missing, then run the benchmarks (JSON in bench/results/)"

# Debian packages: apt-get runs only when one is missing.
deps:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y --no-install-recommends $$missing; \
	fi

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q "scikit-build-core>=0.9" "pybind11>=2.11" ninja cmake numpy PyYAML Pillow scipy scikit-learn pyswip pytest hypothesis

# pocketsphinx: built from its PyPI source with knowbot's patches (third_party/pocketsphinx/README.md).
$(VENV)/.pocketsphinx: $(wildcard third_party/pocketsphinx/*) | $(PY)
	bash third_party/pocketsphinx/build.sh $(PY)
	@touch $@

venv: deps $(PY) $(VENV)/.pocketsphinx

# The build: an editable install (Python files come from the tree; the extension from build/py).
$(VENV)/.built: $(SOURCES) | $(PY) $(VENV)/.pocketsphinx
	$(PY) -m pip install -q --no-build-isolation -e .
	@touch $@

build: venv $(VENV)/.built

demo: build
	$(VENV)/bin/knowbot map build $(DEMO_MAP) --world $(DEMO_WORLD) --out $(DEMO_OUT)
	@echo "demo outputs in $(DEMO_OUT)/ (semantic_map.png is the picture)"
	@echo; echo "grounding commands in the built-in office world (knowbot ground --world office --batch ...):"
	$(VENV)/bin/knowbot ground --world office --batch examples/office_commands.txt
	@echo; echo "the guided tour on the simulated robot (knowbot demo --world office --out out/tour):"
	$(VENV)/bin/knowbot demo --world office --out out/tour

test: build
	@$(PY) -c "import hypothesis" 2>/dev/null || $(PY) -m pip install -q hypothesis
	@$(PY) -c "import sklearn" 2>/dev/null || $(PY) -m pip install -q scikit-learn
	ctest --test-dir $(BUILD) --output-on-failure --no-tests=error
	$(PY) -m pytest -q tests/python

PIN := $$(command -v taskset >/dev/null && echo taskset -c 0)

bench: build
	$(PY) -m pip install -q snakes py_trees
	$(PIN) $(PY) bench/bench_map_build.py --out bench/results/map_build.json
	$(PIN) $(PY) bench/bench_kb.py --out bench/results/kb.json
	$(PIN) $(PY) bench/bench_language.py --out bench/results/language.json
	$(PIN) $(PY) bench/bench_speech.py --out bench/results/speech.json
	$(PIN) $(PY) bench/bench_pocketsphinx_patch.py --out bench/results/pocketsphinx_patch.json
	$(PIN) $(PY) bench/bench_pnp.py --out bench/results/pnp.json
	$(PIN) $(PY) bench/bench_perception.py --out bench/results/perception.json
	$(PIN) $(PY) bench/bench_profile.py --out bench/results/profile.json
	$(PIN) $(PY) bench/bench_tasks.py --out bench/results/tasks.json
	$(PIN) $(PY) bench/bench_tour.py --out bench/results/tour.json

clean:
	rm -rf build out $(VENV)

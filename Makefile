# The two commands a new user types are `make reproduce` and `make test`;
# every target installs what is missing (deps) and builds first.
BUILD ?= build
JOBS ?= $(shell nproc)
# Warnings are errors in CI (CI=true), plain warnings elsewhere.
WERROR := $(if $(filter true 1 yes,$(CI)),ON,OFF)
# libqhull-dev: mujoco's CMake config names its include directory.
DEB_PACKAGES := cmake g++ make git pkg-config libeigen3-dev libmujoco-dev coinor-libipopt-dev \
  libbenchmark-dev nlohmann-json3-dev libgtest-dev libcli11-dev python3-matplotlib parallel \
  libqhull-dev
PYTHON := /usr/bin/python3

.PHONY: deps build test bench reproduce gate gate-update clean

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing" $$missing; \
	  if [ "$$(id -u)" != 0 ]; then echo "make deps: run as root to apt-get install:" $$missing >&2; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DMPC_WERROR=$(WERROR) > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) -j $(JOBS) --output-on-failure --timeout 600
	$(PYTHON) harness/gate.py --mpcbench $(BUILD)/mpcbench

gate: build
	$(PYTHON) harness/gate.py --mpcbench $(BUILD)/mpcbench

gate-update: build
	$(PYTHON) harness/gate.py --mpcbench $(BUILD)/mpcbench --update

LATEST := results/latest
bench: build
	@mkdir -p $(LATEST)/figures
	$(BUILD)/microbench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
	  --benchmark_min_time=0.1 --benchmark_out=$(LATEST)/microbench.json --benchmark_out_format=json
	$(PYTHON) plots/scaling.py $(LATEST)/microbench.json --out $(LATEST)/figures/scaling
	$(PYTHON) plots/time_split.py $(LATEST)/microbench.json --out $(LATEST)/figures/time_split

reproduce: build
	harness/reproduce.sh $(BUILD)/mpcbench $(LATEST)

clean:
	rm -rf $(BUILD) results/latest

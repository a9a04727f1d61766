# The two commands a new user types are `make reproduce` and `make test`;
# every target installs what is missing (deps) and builds first.
BUILD ?= build
JOBS ?= $(shell nproc)
# Warnings are errors in CI (CI=true), plain warnings elsewhere.
WERROR := $(if $(filter true 1 yes,$(CI)),ON,OFF)
# libqhull-dev: mujoco's CMake config names its include directory.
# mpcbench render: EGL (libegl-dev; CMake's FindOpenGL also wants libOpenGL,
# libopengl-dev) with Mesa's software renderer (libegl-mesa0, libgl1-mesa-dri)
# for MuJoCo offscreen, ffmpeg to encode.
DEB_PACKAGES := cmake g++ make git pkg-config libeigen3-dev libmujoco-dev coinor-libipopt-dev \
  libbenchmark-dev nlohmann-json3-dev libgtest-dev libcli11-dev python3-matplotlib parallel \
  libqhull-dev libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri ffmpeg
PYTHON := /usr/bin/python3
# ccache (CMakeLists.txt uses it when installed) hashes paths relative to the
# checkout, so a clone elsewhere reuses the cache.
export CCACHE_BASEDIR := $(CURDIR)

.PHONY: deps build test test-asan test-slurm fuzz bench reproduce robustness frontier soak gate gate-update readme-tables clean

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing" $$missing; \
	  if [ "$$(id -u)" != 0 ]; then echo "make deps: run as root to apt-get install:" $$missing >&2; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# The studies need only mpcbench: they build it alone (the tests and the
# benchmarks are about half of a clean build's time).
BUILD_TARGETS :=
reproduce robustness frontier soak test-slurm: BUILD_TARGETS := --target mpcbench
build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DMPC_WERROR=$(WERROR) > /dev/null
	@cmake --build $(BUILD) -j $(JOBS) $(BUILD_TARGETS)

test: build
	ctest --test-dir $(BUILD) -j $(JOBS) --output-on-failure --timeout 600
	$(PYTHON) harness/orchestration gate --mpcbench $(BUILD)/mpcbench

# Sanitizer builds, each in a directory of its own: -O1 without NDEBUG, so
# that assert() and Eigen's index and size checks are live as well. (At -O2
# the closed-loop tests ran 25-30 % faster, but ModelDefaults' bit-for-bit
# circle differed in its last bit: measured, not taken.)
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
SANITIZER_FLAGS := -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" \
  -DMPC_WERROR=$(WERROR)
# A finding fails: UBSan stops at its first report (halt_on_error, and the
# code is built without recovery), ASan at its first error, LeakSanitizer at
# exit.
SANITIZER_ENV := ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# The unit tests under AddressSanitizer and UBSan (GCC's undefined set does
# not include float-cast-overflow: named here). Left out, to keep .ci/run
# within its 45 minutes (it took 2743 s with them):
# - tests labelled python, which run no C++ of the suite's own;
# - the studies driven from Python through mpcbench, the gate, the tuning,
#   the frontier and the fault injection (690 s of the sanitizer run at -O2):
#   their C++ is mpcbench's run, sweep and output paths, which the in-process
#   ClosedLoop, Cli and Output tests run under the sanitizers;
# - the robots-and-tasks closed loops of the iiwa on its default task, the
#   circle: ClosedLoop's AgdWithEightIterations... and DdpWithTwoIterations...
#   run the same solvers on the same model and task, and the Panda and UR5e
#   runs the model-defaults path (150 s).
# The Render tests run without LeakSanitizer: its tracer crashed at the exit
# of a Render test ("Tracer caught signal 11", with Mesa's EGL threads
# alive), a failure of the tool, not a leak.
ASAN_EXCLUDE := ^(Gate|Tune|Frontier|Faults)\.|^RobotsAndTasks/DefaultTask.ClosedLoopTracksItWithoutDiverging/iiwa_
test-asan: deps
	@cmake -S . -B $(ASAN_BUILD) $(SANITIZER_FLAGS) \
	  -DMPC_SANITIZE=address,undefined,float-cast-overflow > /dev/null
	@$(SANITIZER_ENV) cmake --build $(ASAN_BUILD) -j $(JOBS) --target unit_tests allocation_test
	$(SANITIZER_ENV) ctest --test-dir $(ASAN_BUILD) -j $(JOBS) --output-on-failure --timeout 1200 \
	  --label-exclude python --exclude-regex '$(ASAN_EXCLUDE)|^Render\.'
	$(SANITIZER_ENV) ASAN_OPTIONS=detect_leaks=0:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1 \
	  ctest --test-dir $(ASAN_BUILD) -j $(JOBS) --output-on-failure --timeout 1200 --tests-regex '^Render\.'

# libFuzzer (clang) on each tests/fuzz/NAME_fuzz.cpp (the config, model and
# trajectory-CSV loaders), FUZZ_S seconds each, new inputs kept in $(FUZZ_BUILD)/corpus,
# crashes in $(FUZZ_BUILD)/artifacts; then the Python fuzz loop on each of its
# targets (the gate and sweep files, tests/fuzz/file_fuzz.py). A crash fails
# the target; make test replays the committed corpora.
FUZZ_S ?= 60
FUZZ_TARGETS := $(patsubst tests/fuzz/%_fuzz.cpp,%,$(wildcard tests/fuzz/*_fuzz.cpp))
fuzz: DEB_PACKAGES += clang-14 libclang-rt-14-dev
fuzz: deps
	@cmake -S . -B $(FUZZ_BUILD) $(SANITIZER_FLAGS) -DCMAKE_CXX_COMPILER=clang++-14 -DMPC_FUZZ=ON \
	  -DMPC_SANITIZE=address,undefined > /dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS:%=fuzz_%)
	@failed=; for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t $(FUZZ_BUILD)/artifacts/$$t; \
	  $(SANITIZER_ENV) $(FUZZ_BUILD)/fuzz_$$t -max_total_time=$(FUZZ_S) -timeout=10 \
	    $$([ -f tests/fuzz/$$t.dict ] && echo -dict=tests/fuzz/$$t.dict) \
	    -artifact_prefix=$(FUZZ_BUILD)/artifacts/$$t/ \
	    $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t > $(FUZZ_BUILD)/fuzz_$$t.log 2>&1 \
	    || { failed="$$failed $$t"; tail -n 40 $(FUZZ_BUILD)/fuzz_$$t.log; }; \
	  echo "fuzz_$$t: $$(grep -E '^Done [0-9]+ runs' $(FUZZ_BUILD)/fuzz_$$t.log || echo crashed)," \
	    "$$(ls $(FUZZ_BUILD)/artifacts/$$t | wc -l) crash inputs in $(FUZZ_BUILD)/artifacts/$$t"; \
	done; \
	$(PYTHON) tests/fuzz/file_fuzz.py --seconds $(FUZZ_S) --artifacts $(FUZZ_BUILD)/artifacts \
	  || failed="$$failed file_fuzz"; \
	if [ -n "$$failed" ]; then echo "make fuzz: crashes in:$$failed" >&2; exit 1; fi

# configs/README.md's generated tables (config keys, solver parameters) from
# this build's tables; the unit tests fail until they match.
readme-tables: build
	$(PYTHON) harness/orchestration readme --mpcbench $(BUILD)/mpcbench

gate: build
	$(PYTHON) harness/orchestration gate --mpcbench $(BUILD)/mpcbench

gate-update: build
	$(PYTHON) harness/orchestration gate --mpcbench $(BUILD)/mpcbench --update

LATEST := results/latest
bench: build
	@mkdir -p $(LATEST)/figures
	$(BUILD)/microbench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
	  --benchmark_min_time=0.1 --benchmark_out=$(LATEST)/microbench.json --benchmark_out_format=json
	$(PYTHON) plots/scaling.py $(LATEST)/microbench.json --out $(LATEST)/figures/scaling
	$(PYTHON) plots/time_split.py $(LATEST)/microbench.json --out $(LATEST)/figures/time_split

reproduce: build
	harness/orchestration/reproduce.sh $(BUILD)/mpcbench $(LATEST)

# The robustness studies (configs/sweeps/: payload, torque delay, sensing
# noise, joint friction, model mismatch; agd 8 and ddp 2 iterations and both
# at equal compute), each a sweep into results/latest/robustness/NAME/ with
# its table sweep.csv; reruns skip the runs that are up to date. 92 runs,
# about 15 min on 2 cores.
ROBUSTNESS_SWEEPS := payload delay noise friction mismatch
robustness: build
	@for s in $(ROBUSTNESS_SWEEPS); do \
	  $(PYTHON) harness/orchestration sweep configs/sweeps/$$s.json --mpcbench $(BUILD)/mpcbench \
	    --out $(LATEST)/robustness/$$s || exit 1; done
	$(PYTHON) plots/robustness.py $(LATEST)/robustness --out $(LATEST)/figures
	@if [ -d $(LATEST)/runs ]; then $(PYTHON) plots/report.py $(LATEST); \
	else echo "make robustness: figures in $(LATEST)/figures; make reproduce adds the section to REPORT.md"; fi

# The frontier study into results/latest/frontier/: the tuning (configs/tuning.json,
# harness/orchestration tune), Ipopt converged every cycle, the iterations per cycle of
# every solver (configs/sweeps/frontier-solvers.json) and the control rates
# (frontier-rate.json, one job at a time: wall-clock timing); figures and
# frontier/FRONTIER.md, REPORT.md's section when make reproduce has run.
# 9 min 54 s on 2 quiet cores (measured on a clean clone, December 2026);
# reruns skip the runs that are up to date.
FRONTIER := $(LATEST)/frontier
SWEEP = $(PYTHON) harness/orchestration sweep configs/sweeps/frontier-$(1).json --mpcbench $(BUILD)/mpcbench \
  --out $(FRONTIER)/$(1) $(2)
frontier: build
	$(PYTHON) harness/orchestration tune configs/tuning.json --mpcbench $(BUILD)/mpcbench --out $(FRONTIER)/tune
	$(call SWEEP,reference)
	$(call SWEEP,solvers)
	$(call SWEEP,rate,--jobs 1)
	$(PYTHON) plots/frontier.py $(FRONTIER) --out $(LATEST)/figures
	@if [ -d $(LATEST)/runs ]; then $(PYTHON) plots/report.py $(LATEST); \
	else echo "make frontier: tables in $(FRONTIER)/FRONTIER.md; make reproduce adds the section to REPORT.md"; fi

# Soak: 10 minutes of simulated time (600 000 cycles at 1 kHz) of the
# disturbance scenario under seeded random pushes, agd at 8 iterations and ddp
# at 2, one after the other (1 to 3 min of wall time each), into
# $(LATEST)/soak/SOLVER.json: resident memory and the solve-time p99 every
# 10 s; then their slopes. Not part of make test.
SOAK_RUNS := agd:8 ddp:2
soak: build
	@for r in $(SOAK_RUNS); do \
	  $(BUILD)/mpcbench soak configs/disturbance.json --set solver.name=$${r%:*} \
	    --set solver.budget.iterations=$${r#*:} --set duration_s=600 --seed 1 \
	    --out $(LATEST)/soak/$${r%:*}.json || exit 1; done
	$(PYTHON) plots/soak_slopes.py $(foreach r,$(SOAK_RUNS),$(LATEST)/soak/$(firstword $(subst :, ,$(r))).json)

# A sweep as a Slurm job array on a one-node cluster started here (as root:
# installs slurm-wlm and munge when missing), against the same sweep run
# locally. Not part of make test.
test-slurm: build
	harness/orchestration/test_slurm.sh $(BUILD)/mpcbench

clean:
	rm -rf $(BUILD) results/latest

# Thin user-facing wrapper around CMake. Every verb installs what is missing and builds first.
#   make test    unit, scenario, daemon and simulation tests, release build and an ASan/UBSan
#                build (known failures run with WILL_FAIL; a skipped test fails the run unless
#                ISMPC_ALLOW_SKIP names it, see tests/run_ctest.sh)
#   make demo    the main job: the paper's Sims 2 and 4 and HRP-4's cusp walk on the LIP, then
#                ismpcd + simd walking commands over LCM (LIP plant; then the simulated NAO and
#                HRP-4 in ODE, closed loop on the shipped configuration), recorded, plotted and
#                rendered
#   make bench   solve and tick times (median / p99 / max; by kind of tick: feasible, pulled
#                back, softened, guarded), DAQP on the same QPs, LCM latency, real-time runs,
#                the simulation's real-time factor and physics step, the randomized walk battery
#                (lockstep and real time), push recovery
#   make report  runs every scenario (offline LIP runs, closed-loop and push tests) and writes an
#                HTML report: build/release/report/index.html (make test leaves one too)
# Options: WERROR=ON (CI), JOBS=N.

MAKEFLAGS += --no-print-directory

BUILD   ?= build
JOBS    ?= 2
WERROR  ?= OFF
RELEASE := $(BUILD)/release
ASAN    := $(BUILD)/asan
DEMO    := $(BUILD)/demo

.PHONY: all deps build asan test bench demo report clean

all: build

deps:
	@tools/deps.sh

build: deps
	@cmake -S . -B $(RELEASE) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISMPC_WERROR=$(WERROR) >/dev/null
	@cmake --build $(RELEASE) -j $(JOBS)

asan: deps
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISMPC_SANITIZE=ON -DISMPC_WERROR=$(WERROR) >/dev/null
	@cmake --build $(ASAN) -j $(JOBS)

test: build asan
	@echo "== tests (release build)"
	@tests/run_ctest.sh $(RELEASE) --output-on-failure -j $(JOBS) -LE bench; rc=$$?; \
	  cd $(CURDIR) && .venv/bin/python tools/ismpc_report.py --build $(RELEASE) >/dev/null; exit $$rc
	@echo "   report of this run: $(RELEASE)/report/index.html"
	@echo "== tests (AddressSanitizer + UBSan build; the ODE scenario runs only in the release build)"
	@ISMPC_SANITIZED=1 tests/run_ctest.sh $(ASAN) --output-on-failure -j $(JOBS) -LE 'bench|sim_ode'

bench: build
	@$(RELEASE)/ismpc-bench
	@echo; echo "== section 4 again with ismpcd's deadline guard (0.7 x the period per tick)"
	@$(RELEASE)/ismpc-bench --structured --only pushed --tick-budget 0.7 | sed -n '/^4\./,$$p'
	@echo; echo "== DAQP (outside anchor) on QPs of section 4's structured runs"
	@rm -rf $(RELEASE)/bench-qp && mkdir -p $(RELEASE)/bench-qp
	@$(RELEASE)/ismpc-bench --structured --only pushed --dump-qp $(RELEASE)/bench-qp >/dev/null
	@.venv/bin/python tools/ismpc_daqp_bench.py $(RELEASE)/bench-qp
	@echo; echo "== LCM: lockstep answer latency (state published -> plan received, simd's clock)"
	@tests/daemons/bench_latency.sh $(RELEASE)
	@echo; echo "== real time: HRP-4 at 200 Hz for 20 s (deadline 5 ms per tick)"
	@cd $(RELEASE) && ctest -R 'daemon_timing_hrp4|daemon_timing_guard' -V 2>&1 | grep -E 'ok |FAIL|info ' || true
	@echo; echo "== simulation: real-time factor and physics step (ODE plant, lockstep, ismpcd in the loop)"
	@tests/sim/bench_sim.sh $(RELEASE)
	@echo; echo "== randomized walk battery, lockstep (ODE robots, the shipped configuration, seed 1)"
	@.venv/bin/python tests/sim/battery.py --build $(RELEASE) --robot nao --seed 1 --count 50
	@.venv/bin/python tests/sim/battery.py --build $(RELEASE) --robot hrp4 --seed 1 --count 50
	@echo; echo "== randomized walk battery, real time (seed 1, the first 10 walks)"
	@.venv/bin/python tests/sim/battery.py --build $(RELEASE) --robot nao --seed 1 --count 10 --realtime
	@.venv/bin/python tests/sim/battery.py --build $(RELEASE) --robot hrp4 --seed 1 --count 10 --realtime
	@echo; echo "== push recovery: largest push survived (LIP plant)"
	@.venv/bin/python tests/sim/push_recovery.py --build $(RELEASE) --plant lip --out $(RELEASE)/push-recovery-lip
	@echo; echo "== push recovery: largest push survived (ODE robots, closed loop)"
	@.venv/bin/python tests/sim/push_recovery.py --build $(RELEASE) --plant ode --out $(RELEASE)/push-recovery-ode
	@echo; echo "== pushes at any gait phase: 8 directions x 4 phases (ODE robots, closed loop, adaptation on)"
	@.venv/bin/python tests/sim/push_phases.py --build $(RELEASE) --out $(RELEASE)/push-phases

demo: build
	@mkdir -p $(DEMO)
	@for s in hrp4_cusp sim2_ismpc_periodic sim2_standard sim4_anticipative sim4_periodic; do \
	  echo "== $$s"; \
	  $(RELEASE)/ismpc-plan tools/scenarios/$$s.scn --summary --csv $(DEMO)/$$s.csv \
	    --footsteps $(DEMO)/$$s.footsteps.csv --plot $(DEMO)/$$s.png; rc=$$?; \
	  [ $$rc -eq 0 ] || [ $$rc -eq 3 ] || exit $$rc; \
	done
	@if [ -x $(RELEASE)/ismpc-render ]; then \
	  GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=1 $(RELEASE)/ismpc-render --csv $(DEMO)/hrp4_cusp.csv \
	    --footsteps $(DEMO)/hrp4_cusp.footsteps.csv --robot hrp4 --strobe 16 --size 800x500 \
	    --out $(DEMO)/hrp4_cusp_lip_strobe.png; fi
	@tools/demo-daemons.sh $(RELEASE) $(DEMO) tools/scenarios/hrp4_cusp.scn tools/scenarios/nao_l.scn
	@tools/demo-daemons.sh $(RELEASE) $(DEMO) --plant ode tools/scenarios/nao_l.scn tools/scenarios/hrp4_cusp.scn
	@echo "demo: plots and snapshots in $(DEMO)/*.png, LCM logs in $(DEMO)/*.lcm"

report: build
	@.venv/bin/python tools/ismpc_report.py --build $(RELEASE) --run

clean:
	rm -rf $(BUILD)

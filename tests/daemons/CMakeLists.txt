# Daemon tests: ismpcd, simd and the LCM tools talking over LCM (the drivers in this folder; the
# options they share, dt_common, and dt_out, dt_timeout_scale come from tests/CMakeLists.txt).
#
# Each test is a shell driver run by tools/netns-run, i.e. in a private network namespace whose
# only interface is lo (never the host network), with its own ISMPC_LCM_PORT so that tests can
# run in parallel. netns-run exits 77 when user namespaces are unavailable: ctest reports SKIP.
# The binaries come in as arguments, so the same drivers run on the release and the sanitizer
# build; `make test` sets ISMPC_SANITIZED=1 for the latter and the drivers scale their waits.
# Artefacts (log.lcm, each process's stdout/stderr, the checker's report) stay in
# <build>/daemon-tests/<test>/. All tests carry the label `daemons` (ctest -L daemons).
#
# Every daemon test is RUN_SERIAL: the timing and real-time tests would see other load as
# deadline misses, and the lockstep walks' commands (ismpc-cmd, in robot time) land on time.

if(TARGET ismpcd AND TARGET simd AND TARGET ismpc-cmd AND TARGET ismpc-replay AND TARGET ismpc-record)
  set(dt_src ${CMAKE_CURRENT_SOURCE_DIR})
  # ctest's own bound on a test (s) is ${dt_timeout_scale} x the one given: the drivers' waits
  # are x20 in the sanitizer build, so is this

  # ismpc_daemon_test(NAME PORT TIMEOUT_S SCRIPT ARGS...)
  function(ismpc_daemon_test name port timeout script)
    math(EXPR t "${timeout} * ${dt_timeout_scale}")
    add_test(NAME ${name}
             COMMAND ${PROJECT_SOURCE_DIR}/tools/netns-run ${dt_src}/${script}
                     --out ${dt_out}/${name} ${dt_common} ${ARGN}
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    # RUN_SERIAL: see the top of this file
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "ISMPC_LCM_PORT=${port}"
                         SKIP_RETURN_CODE 77 TIMEOUT ${t} LABELS daemons RUN_SERIAL ON)
  endfunction()

  # 1. lockstep walks; their logs are fixtures of the replay and plot tests
  ismpc_daemon_test(daemon_walk_lockstep_nao 7731 120 test_walk.sh
                    --robot nao --scenario ${ISMPC_SCENARIO_DIR}/nao_forward.scn
                    --duration 8)
  set_tests_properties(daemon_walk_lockstep_nao PROPERTIES FIXTURES_SETUP daemon_nao_log)
  ismpc_daemon_test(daemon_walk_lockstep_hrp4 7732 120 test_walk.sh
                    --robot hrp4 --scenario ${dt_src}/hrp4_short.scn --duration 6)

  # 2. the NAO walk's log replayed into a fresh ismpcd, plans compared bit for bit
  ismpc_daemon_test(daemon_replay 7733 120 test_replay.sh
                    --log ${dt_out}/daemon_walk_lockstep_nao/log.lcm --robot nao)
  set_tests_properties(daemon_replay PROPERTIES FIXTURES_REQUIRED daemon_nao_log)

  # the plot tool on the same log (no LCM traffic: reads the file only, no namespace needed)
  add_test(NAME daemon_plot
           COMMAND ${dt_src}/test_plot_log.sh --out ${dt_out}/daemon_plot
                   --plot ${PROJECT_BINARY_DIR}/ismpc-plot --log ${dt_out}/daemon_walk_lockstep_nao/log.lcm
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  math(EXPR t "120 * ${dt_timeout_scale}")
  set_tests_properties(daemon_plot PROPERTIES FIXTURES_REQUIRED daemon_nao_log TIMEOUT ${t}
                       SKIP_RETURN_CODE 77 LABELS daemons)

  # 3. bad input: commands (with simd walking), states (the driver plays the robot), a stale
  #    command (real-time simd, so that the timeout is a wall-clock matter)
  ismpc_daemon_test(daemon_bad_commands 7734 120 test_bad_commands.sh)
  ismpc_daemon_test(daemon_bad_states 7735 120 test_bad_states.sh)
  ismpc_daemon_test(daemon_stale_command 7736 120 test_stale_command.sh)

  # 4. ismpcd killed mid-walk and restarted; simd waits and republishes
  ismpc_daemon_test(daemon_restart 7737 120 test_restart.sh)

  # 5. the recorder every test reads keeps a burst whole while it is stopped for 0.5 s
  ismpc_daemon_test(daemon_record 7757 60 test_record.sh)

  # 6. the fault battery: one test per fault a fuzzing campaign found (daemons/README.md has the
  #    fault table). ismpcd's cases: drive_faults.py plays the robot and checks ismpcd's own
  #    counters; simd's: test_sim_faults.sh.
  set(dt_port 7741) # 7741..7750, msg_lost 7758; simd's cases 7751..7755, the decoder fuzz 7756
  foreach(case absurd_state future_state nonfinite_state epoch counts_contacts second_publisher
               no_states)
    ismpc_daemon_test(daemon_fault_${case} ${dt_port} 60 test_faults.sh --case ${case})
    math(EXPR dt_port "${dt_port} + 1")
  endforeach()
  foreach(case refused_command time_jump far_jump)
    ismpc_daemon_test(daemon_fault_${case} ${dt_port} 60 test_faults.sh --case ${case} --open-loop)
    math(EXPR dt_port "${dt_port} + 1")
  endforeach()

  # lost messages: gaps in the commands' and the states' seq, and a command flood into a stopped ismpcd
  ismpc_daemon_test(daemon_fault_msg_lost 7758 60 test_faults.sh --case msg_lost)
  ismpc_daemon_test(daemon_fault_sim_reset_lockstep 7751 60 test_sim_faults.sh --case reset)
  ismpc_daemon_test(daemon_fault_sim_reset_realtime 7752 60 test_sim_faults.sh --case reset --realtime)
  ismpc_daemon_test(daemon_fault_sim_reset_paths 7753 60 test_sim_faults.sh --case reset_paths --at 0.5)
  ismpc_daemon_test(daemon_fault_sim_second_publisher 7755 60 test_sim_faults.sh
                    --case second_publisher --at 0.5)
  ismpc_daemon_test(daemon_fault_sim_push_ode 7754 120 test_sim_faults.sh --case push --plant ode
                    --at 0.5 --duration 3)
  if(TARGET ismpc-plan)
    # no LCM: ismpc-plan on scenario values that pass the number parser but not the generator
    add_test(NAME fault_scenario_values
             COMMAND ${dt_src}/test_scenario_values.sh $<TARGET_FILE:ismpc-plan>
                     ${PROJECT_BINARY_DIR}/daemon-tests/fault_scenario_values
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(fault_scenario_values PROPERTIES LABELS "daemons;fuzz" TIMEOUT 60)
  endif()

  # 7. seeded fuzzing: the decoders of ismpcd (commands, states) and simd (sim commands) over LCM,
  #    and the files ismpc-plan and ismpc-qpsolve read (no LCM: no namespace)
  ismpc_daemon_test(daemon_fuzz_decoders 7756 120 test_fuzz_decoders.sh --seed 15 --count 3000)
  if(TARGET ismpc-plan AND TARGET ismpc-qpsolve)
    add_test(NAME fuzz_files
             COMMAND ${dt_python} ${PROJECT_SOURCE_DIR}/tests/fuzz_files.py
                     --plan $<TARGET_FILE:ismpc-plan> --qpsolve $<TARGET_FILE:ismpc-qpsolve>
                     --src ${PROJECT_SOURCE_DIR} --out ${PROJECT_BINARY_DIR}/fuzz-files
                     --seed 15 --count 400
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    math(EXPR t "120 * ${dt_timeout_scale}")
    set_tests_properties(fuzz_files PROPERTIES TIMEOUT ${t} LABELS fuzz)
  endif()

  # 5. real time, 20 s each, alone on the machine (RUN_SERIAL): NAO at 100 Hz, HRP-4 at 200 Hz.
  ismpc_daemon_test(daemon_timing_nao 7738 120 test_timing.sh --robot nao --seconds 20)
  ismpc_daemon_test(daemon_timing_hrp4 7739 120 test_timing.sh --robot hrp4 --seconds 20)
  #    The deadline guard: HRP-4 with a budget of 10 % of the period (0.5 ms), under its slow
  #    ticks, so that those answer with the plan shifted on, and none is missed.
  #    Not in the sanitizer build: there a tick is ten times slower, a 0.5 ms budget guards nearly
  #    every tick, and the shifted plans run out (ISMPC_MPC_MAX_SHIFTED) into 60-220 ms solves.
  set_tests_properties(daemon_timing_nao daemon_timing_hrp4 PROPERTIES RUN_SERIAL ON)
  #    HRP-4's in make bench, not make test, until the solve has a bounded worst case (issue of
  #    the O(C) solver): its slowest ticks take 3-4 ms of the 5 ms period, and on this idle 2-core
  #    machine 4 of 20 runs (2 of 10 with SCHED_FIFO, 2 of 10 without) missed 1-3 deadlines in
  #    4000 ticks.
  set_tests_properties(daemon_timing_hrp4 PROPERTIES LABELS "daemons;bench")
  #    In make bench, not make test: with a 0.5 ms budget a single late release of the process on
  #    a shared machine is a miss; the guard's behaviour is asserted deterministically by the unit
  #    tests (a clock that ticks per reading).
  if(NOT ISMPC_SANITIZE)
    ismpc_daemon_test(daemon_timing_guard 7740 120 test_timing.sh --robot hrp4 --seconds 8
                      --tick-budget 0.1)
    set_tests_properties(daemon_timing_guard PROPERTIES RUN_SERIAL ON LABELS "daemons;bench")
  endif()
endif()

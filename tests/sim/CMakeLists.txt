# Closed-loop scenario tests (the drivers and checkers in this folder):
# ismpcd --lockstep + simd --lockstep --plant ${sim_plant} + ismpc-cmd --scenario, recorded by
# ismpc-record and checked by tests/sim/check_closed_loop.py (no fall, CoM tracking, ZMP in the
# support polygon, feet landing on the planned footsteps, where the robot ends; see
# tests/sim/README.md). One test per scenario, sim_<scenario>, and one push test per robot,
# sim_push_<robot>. Label `sim` (ctest -L sim). Artefacts in <build>/sim-tests/<test>/.
#
# As the daemon tests (tests/daemons/CMakeLists.txt): each driver runs in tools/netns-run (a private
# network namespace, exit 77 = skip), with its own ISMPC_LCM_PORT (7760 + n), RUN_SERIAL
# (the real-time runs must have the machine), ISMPC_SANITIZED=1 scales the drivers' waits
# and dt_timeout_scale this file's timeouts by 20.
#
# Three sets of the 14 scenarios (NAO: circle, diagonal, forward, forward_backward, l, pause,
# rotate; HRP-4: circle, cusp, diagonal, forward_backward, l, rotate, speedup):
#   sim_lip_<scenario>       closed loop on the LIP plant (the MPC's own model: the checks hold to
#                            rounding, see check_closed_loop.py's BOUNDS), and the push tests
#                            sim_push_<robot> on it;
#   sim_ode_open_<scenario>  the ODE robots (models/, robotctl, simd --plant ode) with ismpcd
#                            --open-loop (its own model's state): label sim_ode;
#   sim_ode_<scenario>       the ODE robots in closed loop on the shipped configuration
#                            (models/<robot>/*.conf: ismpcd's observer, the robot-side
#                            controller's gains),
#                            and the push tests sim_ode_push_<robot>.
# Known failures run with WILL_FAIL (a fix shows as a failure to remove from the list): the
# open-loop ODE runs below and the closed-loop ones that do not pass yet
# (sim_ode_closed_failing).

if(TARGET ismpcd AND TARGET simd AND TARGET ismpc-cmd AND TARGET ismpc-replay AND TARGET ismpc-record)
  set(sim_src ${CMAKE_CURRENT_SOURCE_DIR})
  set(sim_scn ${ISMPC_SCENARIO_DIR})
  set(sim_out ${PROJECT_BINARY_DIR}/sim-tests)
  set(sim_python ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  set(sim_common
    --ismpcd $<TARGET_FILE:ismpcd> --simd $<TARGET_FILE:simd> --cmd $<TARGET_FILE:ismpc-cmd>
    --replay $<TARGET_FILE:ismpc-replay> --record $<TARGET_FILE:ismpc-record> --python ${sim_python} --types ${ISMPC_LCMGEN}/python
    --src ${PROJECT_SOURCE_DIR})
  set(sim_timeout_scale 1)
  if(ISMPC_SANITIZE)
    set(sim_timeout_scale 20)
  endif()

  # ismpc_sim_test(NAME PORT TIMEOUT_S LABELS COMMAND ARGS...): COMMAND run by netns-run
  function(ismpc_sim_test name port timeout labels)
    math(EXPR t "${timeout} * ${sim_timeout_scale}")
    add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/tools/netns-run ${ARGN}
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "ISMPC_LCM_PORT=${port}"
                         SKIP_RETURN_CODE 77 TIMEOUT ${t} LABELS "${labels}" RUN_SERIAL ON)
  endfunction()

  # the open-loop ODE runs that cannot pass: the robot-side controller of the shipped
  # configuration (models/<robot>/stabilizer.conf: the CoM integrator) holds the robot to the
  # plan, and an open-loop plan ignores where the robot is (HRP-4 falls within 3.5 s); they run
  # with WILL_FAIL, so that a change either way shows
  set(sim_ode_open_failing nao_forward_backward hrp4_circle hrp4_cusp hrp4_diagonal
      hrp4_forward_backward hrp4_l hrp4_rotate hrp4_speedup)
  # the closed-loop ODE runs that do not pass yet
  set(sim_ode_closed_failing) # none: all 14 walk

  # one test per scenario and set; the timeout: 60 s plus 20 s per second of robot time (the LIP
  # runs at ~10 x real time for HRP-4, ~40 x for NAO; the ODE plant at ~4-6 x)
  set(sim_port 7760)
  foreach(scenario nao_circle nao_diagonal nao_forward nao_forward_backward nao_l nao_pause nao_rotate
                   hrp4_circle hrp4_cusp hrp4_diagonal hrp4_forward_backward hrp4_l hrp4_rotate
                   hrp4_speedup)
    string(REGEX MATCH "^[a-z0-9]+" robot ${scenario})
    file(STRINGS ${sim_scn}/${scenario}.scn dur REGEX "^[ \t]*duration[ \t]*=")
    string(REGEX REPLACE "^[ \t]*duration[ \t]*=[ \t]*([0-9.]+).*" "\\1" dur "${dur}")
    string(REGEX REPLACE "\\..*" "" dur "${dur}")
    math(EXPR timeout "60 + 20 * ${dur}")
    set(args --robot ${robot} --scenario ${sim_scn}/${scenario}.scn)
    ismpc_sim_test(sim_lip_${scenario} ${sim_port} ${timeout} "sim"
                   ${sim_src}/run_closed_loop.sh --out ${sim_out}/sim_lip_${scenario} ${sim_common}
                   ${args} --plant lip)
    math(EXPR sim_port "${sim_port} + 1")
    ismpc_sim_test(sim_ode_open_${scenario} ${sim_port} ${timeout} "sim;sim_ode"
                   ${sim_src}/run_closed_loop.sh --out ${sim_out}/sim_ode_open_${scenario} ${sim_common}
                   ${args} --plant ode --open-loop)
    if(scenario IN_LIST sim_ode_open_failing)
      set_tests_properties(sim_ode_open_${scenario} PROPERTIES WILL_FAIL ON)
    endif()
    math(EXPR sim_port "${sim_port} + 1")
    ismpc_sim_test(sim_ode_${scenario} ${sim_port} ${timeout} "sim;sim_ode"
                   ${sim_src}/run_closed_loop.sh --out ${sim_out}/sim_ode_${scenario} ${sim_common}
                   ${args} --plant ode)
    if(scenario IN_LIST sim_ode_closed_failing)
      set_tests_properties(sim_ode_${scenario} PROPERTIES WILL_FAIL ON)
    endif()
    math(EXPR sim_port "${sim_port} + 1")
  endforeach()

  # push tests: tests/sim/push_recovery.py --test runs its short forward walk unpushed (for the
  # push time: mid single support, left foot swinging, after three steps), then pushed; the pushed
  # run is checked like the scenarios, plus "recovered". The forces: about half the largest the
  # push search (push_recovery.py, `make bench`; models/README.md) found survived on the LIP
  # plant with footstep adaptation on, lateral (+y, toward the swing foot); the same forces on
  # the ODE robots in closed loop.
  set(sim_push_direction y)
  set(sim_push_force_nao 1)
  set(sim_push_force_hrp4 10)
  foreach(robot nao hrp4)
    ismpc_sim_test(sim_push_${robot} ${sim_port} 300 "sim"
                   ${sim_python} ${sim_src}/push_recovery.py --build ${PROJECT_BINARY_DIR}
                   --out ${sim_out}/sim_push_${robot} --plant lip --test ${robot}
                   --direction ${sim_push_direction} --force ${sim_push_force_${robot}})
    math(EXPR sim_port "${sim_port} + 1")
    ismpc_sim_test(sim_ode_push_${robot} ${sim_port} 300 "sim;sim_ode"
                   ${sim_python} ${sim_src}/push_recovery.py --build ${PROJECT_BINARY_DIR}
                   --out ${sim_out}/sim_ode_push_${robot} --plant ode --test ${robot}
                   --direction ${sim_push_direction} --force ${sim_push_force_${robot}})
    math(EXPR sim_port "${sim_port} + 1")
  endforeach()

  # The randomized walk battery's fixed subset (tests/sim/battery.py: seed 1, walks 0-7 per
  # robot, lockstep, ODE robots), each walk checked like the scenarios; the walks known to fail
  # are listed (models/README.md gives the causes) and must fail, so that a fix shows too.
  set(sim_battery_known_failing_nao 5)
  set(sim_battery_known_failing_hrp4 7)
  set(sim_battery_timeout_nao 300)
  set(sim_battery_timeout_hrp4 600)
  # The real-time closed-loop walks (tests/sim/run_realtime.sh): both daemons as the top README
  # starts them, without --lockstep. HRP-4 at 200 Hz needs a bounded worst-case tick first (its
  # soft-fallback and slow feasible ticks overrun the 5 ms period): WILL_FAIL until then.
  foreach(robot nao hrp4)
    ismpc_sim_test(sim_battery_${robot} ${sim_port} ${sim_battery_timeout_${robot}} "sim;sim_ode"
                   ${sim_python} ${sim_src}/battery.py --build ${PROJECT_BINARY_DIR}
                   --out ${sim_out}/sim_battery_${robot} --robot ${robot} --seed 1 --first 0 --count 8
                   --test --known-failing "${sim_battery_known_failing_${robot}}")
    math(EXPR sim_port "${sim_port} + 1")
    ismpc_sim_test(sim_realtime_${robot} ${sim_port} 120 "sim;sim_ode;realtime"
                   ${sim_src}/run_realtime.sh --out ${sim_out}/sim_realtime_${robot} ${sim_common}
                   --robot ${robot} --scenario ${sim_src}/realtime_${robot}.scn --plant ode)
    math(EXPR sim_port "${sim_port} + 1")
  endforeach()
  set_tests_properties(sim_realtime_hrp4 PROPERTIES WILL_FAIL ON)
endif()

# Robot model tests (models/<robot>/, the checker in this folder). Label `models`
# (ctest -L models).
#
#   model_check_urdf_<robot>  urdfdom's check_urdf parses the URDF (exit 0). When check_urdf is
#                             not installed (Debian: liburdfdom-tools) the test fails, saying so.
#   model_figures_<robot>     tests/models/check_model.py: an FK of its own (xml.etree + numpy, not
#                             urdfdom) against the published figures, the posture and gait.conf;
#                             also runs ismpc-plan on a scenario made of gait.conf's lines.

find_program(ISMPC_CHECK_URDF check_urdf)
set(models_python ${PROJECT_SOURCE_DIR}/.venv/bin/python)
set(models_dir ${PROJECT_SOURCE_DIR}/models)

foreach(robot nao hrp4)
  if(ISMPC_CHECK_URDF)
    add_test(NAME model_check_urdf_${robot}
             COMMAND ${ISMPC_CHECK_URDF} ${models_dir}/${robot}/${robot}.urdf
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  else()
    add_test(NAME model_check_urdf_${robot}
             COMMAND sh -c "echo 'check_urdf not found: install liburdfdom-tools and re-run cmake' >&2; exit 1"
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  endif()
  add_test(NAME model_figures_${robot}
           COMMAND ${models_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_model.py
                   --robot ${robot}
                   --urdf ${models_dir}/${robot}/${robot}.urdf
                   --posture ${models_dir}/${robot}/posture.conf
                   --gait ${models_dir}/${robot}/gait.conf
                   --ismpc-plan $<TARGET_FILE:ismpc-plan>
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(model_check_urdf_${robot} model_figures_${robot}
                       PROPERTIES LABELS models TIMEOUT 300)
endforeach()

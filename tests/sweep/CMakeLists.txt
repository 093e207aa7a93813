# The sweep's pytest files (python/graspsim/sweep*.py): one CTest test per file, label python, on the
# build tree's package and program. Registered whether or not the module is built: without it
# (GRASPSIM_PYTHON off, as in a sanitized build) each file skips and CTest reports it skipped.
set(sweep_python /usr/bin/python3)
if(DEFINED Python3_EXECUTABLE)
  set(sweep_python ${Python3_EXECUTABLE})
endif()
file(GLOB sweep_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${sweep_tests})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python.sweep.${name} COMMAND ${sweep_python} -m pytest -q -p no:cacheprovider ${test})
  set_tests_properties(python.sweep.${name} PROPERTIES LABELS python TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "the Python module is not built"
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRASPSIM_PROGRAM=$<TARGET_FILE:graspsim>;GRASPSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

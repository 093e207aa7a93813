# The Python module (README.md): the package graspsim, pure Python (graspsim/) over the extension
# graspsim._core (src/, pybind11). The build puts both into build/python/graspsim, so that
# PYTHONPATH=build/python imports it; `cmake --install` puts them into the interpreter's
# site-packages.

# Every library the extension links goes into a shared object: position-independent code.
# -fno-semantic-interposition: nothing interposes their functions (they are linked statically), so
# the optimiser inlines across them as it does without -fPIC (the tick keeps its speed).
foreach(lib graspsim_sim graspsim_sim_hull graspsim_contact graspsim_avatar graspsim_haptics graspsim_scene_format
            graspsim_session)
  if(TARGET ${lib})
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endif()
endforeach()

set(package_dir ${PROJECT_BINARY_DIR}/python/graspsim)
pybind11_add_module(graspsim_python MODULE NO_EXTRAS
  src/module.cpp
  src/json_python.cpp
  src/scene_binding.cpp
  src/result_binding.cpp
  src/session_binding.cpp)
set_target_properties(graspsim_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(graspsim_python PRIVATE ${GRASPSIM_INCLUDE_ROOT})
# the built-in device backends only (scripted, operator, replay): Python runs offline, and the
# hardware backends stay the program's
target_link_libraries(graspsim_python PRIVATE graspsim::session nlohmann_json::nlohmann_json)
target_compile_definitions(graspsim_python PRIVATE GRASPSIM_DATA_DIR="${GRASPSIM_DATA_DIR}")

# The pure-Python files, copied beside the extension at build time (an edit is picked up by the
# next build).
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/graspsim/*.py)
set(package_copies)
foreach(src ${package_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${package_dir}/${name}
                     DEPENDS ${src} COMMENT "python/graspsim/${name}")
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(graspsim_python_package ALL DEPENDS ${package_copies})
add_dependencies(graspsim_python graspsim_python_package)

# Installed into the interpreter's platlib (/usr/local/lib/python3.X/dist-packages on Debian, on
# its sys.path); GRASPSIM_PYTHON_INSTALL_DIR puts it elsewhere.
if(NOT DEFINED GRASPSIM_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE platlib OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE platlib_failed)
  if(platlib_failed OR platlib STREQUAL "")
    set(platlib ${Python3_SITEARCH})
  endif()
  set(GRASPSIM_PYTHON_INSTALL_DIR ${platlib} CACHE PATH "Where cmake --install puts the Python package graspsim")
endif()
install(TARGETS graspsim_python LIBRARY DESTINATION ${GRASPSIM_PYTHON_INSTALL_DIR}/graspsim COMPONENT python)
install(FILES ${package_sources} DESTINATION ${GRASPSIM_PYTHON_INSTALL_DIR}/graspsim COMPONENT python)

# pytest, one CTest test per file (label python), on the build tree's package and program.
if(BUILD_TESTING AND PROJECT_IS_TOP_LEVEL)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${python_tests})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRASPSIM_PROGRAM=$<TARGET_FILE:graspsim>;GRASPSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};GRASPSIM_BUILD_DIR=${PROJECT_BINARY_DIR};GRASPSIM_PYTHON_INSTALL_DIR=${GRASPSIM_PYTHON_INSTALL_DIR}")
  endforeach()
endif()

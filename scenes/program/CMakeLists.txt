# graspsim, the program (README.md): main, the subcommands and their options (CLI11), the
# program-wide device registry (the only place the hardware backends are linked) and the
# allocation counter that `graspsim bench` reads.
# The program-wide device registry: the built-in backends and, where they were built, the
# hardware ones; the benchmarks and tests that run scenes as the program does link it too.
add_library(graspsim_program_registry STATIC program_registry.cpp)
add_library(graspsim::program_registry ALIAS graspsim_program_registry)
target_include_directories(graspsim_program_registry PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_program_registry PUBLIC graspsim::haptics)
if(TARGET graspsim::haptics_hw)
  # the glove joins the hardware's serial link and codec to the avatar's hand (its fingertips
  # from the curls), so it lives here, where both may be included, and not in haptics/hw
  target_sources(graspsim_program_registry PRIVATE glove_device.cpp glove_backend.cpp)
  target_link_libraries(graspsim_program_registry PUBLIC graspsim::haptics_hw graspsim::avatar)
  target_compile_definitions(graspsim_program_registry PRIVATE GRASPSIM_HAVE_HW)
endif()

add_executable(graspsim main.cpp cli.cpp cli_hand.cpp cli_hand_tracked.cpp cli_devices.cpp cli_run.cpp cli_check.cpp check_report.cpp cli_bench.cpp
  cli_sweep.cpp
  # its operator new counts every call: graspsim bench reports the allocations per tick
  ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp)
# where the README and the scripts name it: build/scenes/graspsim
set_target_properties(graspsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/scenes)
target_link_libraries(graspsim PRIVATE graspsim::session graspsim::render graspsim::scene_bench
  graspsim::program_registry CLI11::CLI11 nlohmann_json::nlohmann_json)
set_source_files_properties(cli.cpp PROPERTIES COMPILE_DEFINITIONS GRASPSIM_DATA_DIR="${GRASPSIM_DATA_DIR}")
# `graspsim sweep` execs the Debian interpreter (it has Dask, pandas, numpy) on the build tree's package
if(NOT DEFINED GRASPSIM_SWEEP_PYTHON)
  set(GRASPSIM_SWEEP_PYTHON /usr/bin/python3)
  if(DEFINED Python3_EXECUTABLE)
    set(GRASPSIM_SWEEP_PYTHON ${Python3_EXECUTABLE})
  endif()
endif()
set_source_files_properties(cli_sweep.cpp PROPERTIES COMPILE_DEFINITIONS
  "GRASPSIM_PYTHON=\"${GRASPSIM_SWEEP_PYTHON}\";GRASPSIM_PYTHON_BUILD_DIR=\"${PROJECT_BINARY_DIR}/python\"")

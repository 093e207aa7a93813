# libFuzzer harnesses, one per reader. scripts/fuzz.sh configures a clang build with
# -DGRASPSIM_FUZZ=ON (-fsanitize=fuzzer,address,undefined) and runs one. In every other build
# each harness is linked with replay_main.cpp instead and CTest runs it over its committed
# corpus (corpus/<target>/, crash regressions included): seconds, in the Release and the
# sanitizer runs of scripts/test.sh alike.
option(GRASPSIM_FUZZ "Build the libFuzzer harnesses (clang only; see scripts/fuzz.sh)" OFF)
foreach(target session_log trajectory_json trajectory_csv tracked_hand gravity scene gltf glove_line)
  if(GRASPSIM_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} fuzz_${target}.cpp replay_main.cpp)
    add_test(NAME fuzz_corpus.${target} COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(fuzz_corpus.${target} PROPERTIES LABELS "haptics;fuzz")
  endif()
  if(target STREQUAL "scene" OR target STREQUAL "gltf")
    target_link_libraries(fuzz_${target} PRIVATE graspsim::session)
    target_compile_definitions(fuzz_${target} PRIVATE GRASPSIM_DATA_DIR="${GRASPSIM_DATA_DIR}"
      GRASPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(NOT GRASPSIM_FUZZ)
      set_tests_properties(fuzz_corpus.${target} PROPERTIES LABELS "scenes;fuzz")
    endif()
  elseif(target STREQUAL "glove_line")
    target_link_libraries(fuzz_${target} PRIVATE graspsim::haptics_hw)
  else()
    target_link_libraries(fuzz_${target} PRIVATE graspsim::haptics)
  endif()
endforeach()

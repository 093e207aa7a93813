include(GoogleTest)

# Shared by every test program: the allocation counter (docs/architecture.md: nothing allocates in the tick).
add_library(graspsim_test_support STATIC support/alloc_counter.cpp)
target_include_directories(graspsim_test_support PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_test_support PUBLIC GTest::gtest)

# graspsim_add_test(NAME <exe> LABEL <folder> SOURCES ... LIBS ...)
# One GoogleTest program; every test in it carries the CTest label of its folder.
function(graspsim_add_test)
  cmake_parse_arguments(T "" "NAME;LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} graspsim_test_support GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE GRASPSIM_DATA_DIR="${GRASPSIM_DATA_DIR}"
    GRASPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${T_NAME} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(folder sim contact avatar haptics scenes sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
# Another project built against the installed tree.
add_subdirectory(install)

# The readers' libFuzzer harnesses; here each replays its committed corpus (see fuzz/).
add_subdirectory(fuzz)

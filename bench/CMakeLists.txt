# graspsim_add_bench(NAME <exe> SOURCES ... LIBS ...): one Google Benchmark program.
function(graspsim_add_bench)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark_main)
  target_compile_definitions(${B_NAME} PRIVATE GRASPSIM_DATA_DIR="${GRASPSIM_DATA_DIR}")
endfunction()

foreach(folder sim contact avatar haptics scenes render session mujoco)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()

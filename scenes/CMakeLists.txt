# scenes/ joins the modules, one folder and one target per concept (README.md's map); includes
# only point down this list:
#   format/   graspsim::scene_format  the scene file format: description types, loader, glTF meshes
#   hand/     graspsim::scene_hand    the whole hand in the world: its segments' collision shapes
#   session/  graspsim::session       compile, the combined tick and its stages, run, check, outputs
#   render/   graspsim::render        what a run shows: frames, video, plots, glTF, live view
#   bench/    graspsim::scene_bench   the benchmark library behind `graspsim bench`
#   program/  graspsim                the command line; the only one to link CLI11 and the hardware
# examples/ and regression/ are the scene library: data, no target.
add_subdirectory(format)
add_subdirectory(hand)
add_subdirectory(session)
add_subdirectory(render)
add_subdirectory(bench)
add_subdirectory(program)

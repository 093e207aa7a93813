# graspsim::render: what a run shows (scenes/render/README.md): frames drawn offscreen with
# OSMesa, PNG frames, the MP4 and the contact sheet, the plots, the animated glTF, the live view.
# It reads the session's published snapshots and recording; nothing in graspsim::session calls it. The
# process launcher (gnuplot, ffmpeg, chromium without a shell) is here too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(PNG REQUIRED)

add_library(graspsim_render STATIC
  gl.cpp
  geometry.cpp
  camera.cpp
  renderer.cpp
  image.cpp
  watcher.cpp
  live_view.cpp
  live_view_page.cpp
  gltf_export.cpp
  media.cpp
  run_pictures.cpp
  process.cpp)
add_library(graspsim::render ALIAS graspsim_render)
target_include_directories(graspsim_render PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_render
  PUBLIC graspsim::session
  PRIVATE PkgConfig::OSMESA PkgConfig::TURBOJPEG PkgConfig::HTTPLIB PNG::PNG nlohmann_json::nlohmann_json Threads::Threads)

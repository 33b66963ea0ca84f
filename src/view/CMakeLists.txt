# The live view: window, renderer, overlay and replay (issue 15). Depends on gridsph_lib (the
# Snapshot, the case reader, the .pvd reader), never the other way round: the run loop sees the
# view only through model/run_observer.hpp.
foreach(_dep GLFW3 EPOXY IMGUI STB)
  if(NOT ${_dep}_FOUND)
    message(FATAL_ERROR "GRIDSPH_VIEW=ON but pkg-config found no ${_dep}: run scripts/install_deps.sh "
                        "(libglfw3-dev libepoxy-dev libimgui-dev libstb-dev) or configure with -DGRIDSPH_VIEW=OFF")
  endif()
endforeach()
find_package(Threads REQUIRED)
file(GLOB GRIDSPH_VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gridsph_view STATIC ${GRIDSPH_VIEW_SOURCES})
target_link_libraries(gridsph_view PUBLIC gridsph_lib Threads::Threads
                      PRIVATE PkgConfig::GLFW3 PkgConfig::EPOXY PkgConfig::IMGUI PkgConfig::STB)
gridsph_warnings(gridsph_view)

# The tests read the files back with VTK's own readers, so they link those VTK modules directly;
# imported targets are directory-scoped, hence the find_package here.
find_package(MPI COMPONENTS C QUIET)
find_package(VTK 9 CONFIG REQUIRED COMPONENTS CommonCore CommonDataModel IOImage IOXML)

# Rendering needs an X server: run ctest under `xvfb-run -a`. Without DISPLAY the rendering tests
# skip themselves (GTEST_SKIP) with a message saying so; the others need no display.
snell_add_test(viz_ray_fan_test SOURCES ray_fan_test.cpp LIBS snell::viz snell::geometry snell::core)
snell_add_test(viz_colormap_test SOURCES colormap_test.cpp LIBS snell::viz snell::geometry snell::core)
snell_add_test(viz_view_test SOURCES view_test.cpp LIBS snell::viz snell::geometry snell::core)
snell_add_test(png_test SOURCES png_test.cpp
  LIBS snell::viz snell::geometry snell::core VTK::IOImage VTK::CommonDataModel VTK::CommonCore)
snell_add_test(vtp_test SOURCES vtp_test.cpp
  LIBS snell::viz snell::geometry snell::core VTK::IOXML VTK::CommonDataModel VTK::CommonCore)
snell_add_test(viz_from_trace_test SOURCES from_trace_test.cpp
  LIBS snell::viz snell::geometry snell::core)
# Camera pictures are computed, not rendered: no display needed.
snell_add_test(viz_camera_view_test SOURCES camera_view_test.cpp
  LIBS snell::viz snell::geometry snell::core VTK::IOImage VTK::CommonDataModel VTK::CommonCore)
# Spot diagrams are drawn pixel by pixel too: no display needed.
snell_add_test(viz_spot_diagram_test SOURCES spot_diagram_test.cpp
  LIBS snell::viz snell::geometry snell::core VTK::IOImage VTK::CommonDataModel VTK::CommonCore)
# Charts are rendered (VTK's charts in an off-screen window): the rendering tests need a display.
snell_add_test(viz_chart_test SOURCES chart_test.cpp
  LIBS snell::viz snell::geometry snell::core VTK::IOImage VTK::CommonDataModel VTK::CommonCore)
snell_add_test(viz_window_test SOURCES window_test.cpp LIBS snell::viz snell::geometry snell::core)

# Every test here carries the label "viz": `xvfb-run -a ctest -L viz` runs exactly these.
set_property(DIRECTORY APPEND PROPERTY LABELS viz)

# snell::viz — pictures and files of what core traced, through VTK. VTK is PRIVATE: the public
# headers speak in snell's value types (RayFan) and plain options, so a user of snell::viz does not
# compile VTK. Only the VTK modules actually used are found and linked.
#
# snell::geometry is needed too: ray_fan_from_trace tessellates analytic solids. It is PRIVATE
# (viz's public headers include only core's); the top-level CMakeLists.txt refuses
# SNELL_BUILD_VIZ=ON with SNELL_BUILD_GEOMETRY=OFF, and snellConfig.cmake loads geometry for viz.

# Debian's VTK 9.1 config needs MPI's C component found first (hence LANGUAGES C in the project).
find_package(MPI COMPONENTS C QUIET)
set(SNELL_VTK_MODULES
  CommonCore            # vtkNew, arrays
  CommonDataModel       # vtkPolyData, vtkCellArray, vtkPlane, vtkMultiBlockDataSet
  FiltersCore           # vtkCutter, vtkStripper, vtkPolyDataNormals, vtkFeatureEdges
  FiltersGeneral        # vtkContourTriangulator (the filled cross-section)
  InteractionStyle      # vtkInteractorStyleTrackballCamera (window.cpp)
  RenderingCore         # actors, mappers, renderer, window, interactor, vtkWindowToImageFilter
  RenderingOpenGL2      # the OpenGL implementation of RenderingCore (object-factory overrides)
  IOImage               # vtkPNGWriter
  ChartsCore            # vtkChartXY, vtkPlotLine, vtkPlotPoints, vtkAxis (chart.cpp)
  ViewsContext2D        # vtkContextView (chart.cpp)
  RenderingContext2D    # vtkContextScene, vtkPen
  RenderingContextOpenGL2  # the OpenGL 2-D context device (object-factory override)
  RenderingFreeType     # text of titles, tick labels and legends (object-factory override)
  IOXML)                # vtkXMLPolyDataWriter
find_package(VTK 9 CONFIG QUIET COMPONENTS ${SNELL_VTK_MODULES})
if(NOT VTK_FOUND)
  list(JOIN SNELL_VTK_MODULES ", " _snell_vtk_list)
  message(FATAL_ERROR
    "snell::viz needs VTK >= 9 with modules ${_snell_vtk_list}, not found.\n"
    "On Debian/Ubuntu: apt-get install libvtk9-dev (Debian's VTK config also needs MPI: libopenmpi-dev)\n"
    "Or configure with -DSNELL_BUILD_VIZ=OFF.\n"
    "VTK said: ${VTK_NOT_FOUND_MESSAGE}")
endif()
list(TRANSFORM SNELL_VTK_MODULES PREPEND VTK::)

snell_add_library(viz
  SOURCES
    src/ray_fan.cpp
    src/colormap.cpp
    src/view.cpp
    src/fan_polydata.cpp        # RayFan -> vtkPolyData, atomic file writes (internal)
    src/scene_builder.cpp       # the VTK scene png.cpp and window.cpp share (internal)
    src/png.cpp
    src/window.cpp
    src/vtp.cpp
    src/from_trace.cpp
    src/camera_view.cpp         # pinhole-camera pictures (no rendering: vtkImageData -> PNG)
    src/spot_diagram.cpp        # spot diagrams (no rendering either)
    src/chart.cpp               # x-y charts through VTK's charts (off-screen), and as CSV
  PUBLIC_DEPS snell::core
  PRIVATE_DEPS snell::geometry ${SNELL_VTK_MODULES})
# Registers RenderingOpenGL2's factory overrides (vtkRenderWindow -> vtkXOpenGLRenderWindow, ...)
# in snell_viz's own translation units (a PRIVATE compile definition: nothing leaks to users).
vtk_module_autoinit(TARGETS snell_viz MODULES ${SNELL_VTK_MODULES})

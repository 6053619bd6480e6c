# The snell command: one executable, one source file per sub-command (commands.hpp has the table).
find_package(nlohmann_json 3 REQUIRED)

# JSON-lines and hex-float plumbing shared by the sub-commands (and tested by tests/apps). Internal:
# not installed, not exported.
add_library(snell_cli_jsonl STATIC jsonl.cpp)
target_compile_features(snell_cli_jsonl PUBLIC cxx_std_20)
target_include_directories(snell_cli_jsonl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(snell_cli_jsonl
  PUBLIC snell::core
  PRIVATE nlohmann_json::nlohmann_json snell_warnings)

add_executable(snell
  main.cpp
  cmd_refract.cpp
  cmd_intersect.cpp
  cmd_lens.cpp
  cmd_design.cpp
  cmd_materials.cpp
  cmd_bench.cpp       # bench atlas (bench/atlas, linked in by bench/CMakeLists.txt)
  cmd_scene.cpp)      # trace, view, demo
target_compile_definitions(snell PRIVATE SNELL_VERSION="${PROJECT_VERSION}")
target_link_libraries(snell PRIVATE snell_cli_jsonl snell::core nlohmann_json::nlohmann_json snell_warnings)
# `snell intersect` and `snell lens` read mesh and lens files through snell::geometry; without it (SNELL_BUILD_GEOMETRY=OFF)
# the command exists but says so and exits with status 2.
if(TARGET snell::geometry)
  target_link_libraries(snell PRIVATE snell::geometry)
  target_compile_definitions(snell PRIVATE SNELL_CLI_HAVE_GEOMETRY=1)
else()
  target_compile_definitions(snell PRIVATE SNELL_CLI_HAVE_GEOMETRY=0)
endif()
# `snell design` optimises a lens through snell::design (and reads it through geometry); without it
# (SNELL_BUILD_DESIGN=OFF) the command exists but says so and exits with status 2.
if(TARGET snell::design)
  target_link_libraries(snell PRIVATE snell::design)
  target_compile_definitions(snell PRIVATE SNELL_CLI_HAVE_DESIGN=1)
else()
  target_compile_definitions(snell PRIVATE SNELL_CLI_HAVE_DESIGN=0)
endif()
# `snell trace`, `view` and `demo` draw through snell::viz (and read scenes through geometry).
if(TARGET snell::viz)
  target_link_libraries(snell PRIVATE snell::viz)
  target_sources(snell PRIVATE lens_pictures.cpp)  # snell lens --spot / --layout
  target_compile_definitions(snell PRIVATE SNELL_CLI_HAVE_VIZ=1)
else()
  target_compile_definitions(snell PRIVATE SNELL_CLI_HAVE_VIZ=0)
endif()
install(TARGETS snell RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

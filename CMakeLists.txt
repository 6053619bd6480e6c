cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's VTK 9.1 config calls find_package(MPI COMPONENTS C).
project(snell VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Geometric optics with certified decisions: refraction, ray-mesh intersection, lens design")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Tests, benchmarks and apps are on by default only when snell is the top-level project.
option(SNELL_BUILD_TESTS "Build snell's tests" ${PROJECT_IS_TOP_LEVEL})
option(SNELL_BUILD_BENCHMARKS "Build snell's benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SNELL_BUILD_APPS "Build the snell command" ON)
# The heavy layers can be switched off for a core-only build (the kernel needs only GMP and MPFR).
option(SNELL_BUILD_GEOMETRY "Build snell::geometry (OpenMesh, CGAL)" ON)
option(SNELL_BUILD_DESIGN "Build snell::design (Ceres)" ON)
option(SNELL_BUILD_VIZ "Build snell::viz (VTK; needs SNELL_BUILD_GEOMETRY)" ON)
# libFuzzer targets (fuzz/, scripts/fuzz.sh): clang only; instruments the whole build.
option(SNELL_BUILD_FUZZ "Build snell's libFuzzer targets (clang; ASan + UBSan)" OFF)
if(SNELL_BUILD_VIZ AND NOT SNELL_BUILD_GEOMETRY)
  message(FATAL_ERROR
    "SNELL_BUILD_VIZ=ON needs SNELL_BUILD_GEOMETRY=ON: snell::viz tessellates analytic solids "
    "with snell::geometry (ray_fan_from_trace).\n"
    "Configure with -DSNELL_BUILD_GEOMETRY=ON, or also -DSNELL_BUILD_VIZ=OFF.")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(SNELL_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SNELL_BUILD_FUZZ=ON needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
      "configure with -DCMAKE_CXX_COMPILER=clang++ (Debian: clang libclang-rt-14-dev), or see scripts/fuzz.sh.")
  endif()
  # Every snell library is instrumented for coverage and checked by ASan and UBSan; the fuzz
  # targets add the libFuzzer driver (fuzz/CMakeLists.txt).
  # -Wno-pass-failed: the instrumentation keeps clang from vectorising refraction.cpp's
  # `omp simd` loops, which it reports for each; the release build vectorises them.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -Wno-pass-failed)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(SnellWarnings)   # snell_warnings: an interface target, linked privately

set(SNELL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/snell)

add_subdirectory(core)
if(SNELL_BUILD_GEOMETRY)
  add_subdirectory(geometry)
endif()
if(SNELL_BUILD_DESIGN)
  add_subdirectory(design)
endif()
if(SNELL_BUILD_VIZ)
  add_subdirectory(viz)
endif()
if(SNELL_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(SNELL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SNELL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SNELL_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- package -----------------------------------------------------------------------------------
configure_package_config_file(cmake/snellConfig.cmake.in
  ${PROJECT_BINARY_DIR}/snellConfig.cmake
  INSTALL_DESTINATION ${SNELL_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/snellConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/snellConfig.cmake ${PROJECT_BINARY_DIR}/snellConfigVersion.cmake
  DESTINATION ${SNELL_INSTALL_CMAKEDIR})

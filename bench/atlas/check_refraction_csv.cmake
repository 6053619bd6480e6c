# check_refraction_csv.cmake — reads the atlas's §1 table (refraction_kernels.csv) back and checks
# the certified kernel's rows independently of the program's own checks: for every input class,
# both certified forms show 0 TIR misclassifications, a largest T error within the documented
# bound (1 unit of 2^-53, docs/EXACTNESS.md) and 0 cases over it; and every class of the oracle
# has its four kernel rows.
#
#   cmake -DCSV=<dir>/atlas/refraction_kernels.csv -P check_refraction_csv.cmake
cmake_minimum_required(VERSION 3.25)  # list() keeps the empty last field (CMP0007)
if(NOT EXISTS "${CSV}")
  message(FATAL_ERROR "no atlas table at ${CSV} (run snell bench atlas first)")
endif()
file(STRINGS "${CSV}" lines)
list(POP_FRONT lines header)
if(NOT header MATCHES "^class,kernel,cases,refracted \\(oracle\\),refractions per s,ratio to textbook double,max T error \\(2\\^-53\\),cases over 2\\^-53,TIR misclassified,")
  message(FATAL_ERROR "unexpected header in ${CSV}: ${header}")
endif()
set(certified_rows 0)
set(classes)
foreach(line IN LISTS lines)
  string(REPLACE "," ";" f "${line}")
  list(GET f 0 class)
  list(GET f 1 kernel)
  list(APPEND classes ${class})
  if(kernel MATCHES "^certified")
    math(EXPR certified_rows "${certified_rows} + 1")
    list(GET f 6 max_err)
    list(GET f 7 over)
    list(GET f 8 tir_wrong)
    # max_err is printed %g-style (0, 1, 0.5, 2.5e-05, ...); CMake cannot compare floating-point
    # numbers, so accept exactly 0, 1, or the forms of a value below 1.
    if(NOT (max_err STREQUAL "0" OR max_err STREQUAL "1" OR max_err MATCHES "^0\\.[0-9]+$" OR max_err MATCHES "^[1-9](\\.[0-9]+)?e-[0-9]+$"))
      message(FATAL_ERROR "${class}, ${kernel}: largest T error ${max_err} x 2^-53 exceeds the bound 1")
    endif()
    if(NOT over STREQUAL "0" OR NOT tir_wrong STREQUAL "0")
      message(FATAL_ERROR "${class}, ${kernel}: ${over} cases over 2^-53, ${tir_wrong} TIR misclassifications")
    endif()
  endif()
endforeach()
list(REMOVE_DUPLICATES classes)
list(LENGTH classes n_classes)
list(LENGTH lines n_rows)
math(EXPR expected_rows "${n_classes} * 4")
math(EXPR expected_certified "${n_classes} * 2")
if(n_classes LESS 13 OR NOT n_rows EQUAL expected_rows OR NOT certified_rows EQUAL expected_certified)
  message(FATAL_ERROR "${CSV}: ${n_rows} rows for ${n_classes} classes (expected 13 or more classes, 4 kernels each)")
endif()
message(STATUS "${n_classes} classes: the certified kernel has 0 TIR misclassifications and T within 2^-53 in every one")

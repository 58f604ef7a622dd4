cmake_minimum_required(VERSION 3.20)
project(rollcd VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROLLCD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Werror)
add_compile_definitions(_DEFAULT_SOURCE _POSIX_C_SOURCE=200809L)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O2)
endif()
if(ROLLCD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

file(GLOB ROLLCD_LIB_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/engine/*.c
  ${PROJECT_SOURCE_DIR}/src/lab/*.c
  ${PROJECT_SOURCE_DIR}/src/analysis/*.c
  ${PROJECT_SOURCE_DIR}/src/io/*.c)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
add_library(rollcd STATIC ${ROLLCD_LIB_SOURCES})
target_include_directories(rollcd
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rollcd PUBLIC m PkgConfig::HDF5 PkgConfig::INIH)

file(GLOB ROLLCD_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.c)
add_executable(rollcd_cli ${ROLLCD_CLI_SOURCES})
set_target_properties(rollcd_cli PROPERTIES OUTPUT_NAME rollcd)
target_include_directories(rollcd_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rollcd_cli PRIVATE rollcd)

file(GLOB ROLLCD_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.c)
if(ROLLCD_BENCH_SOURCES)
  add_executable(rollcd_bench ${ROLLCD_BENCH_SOURCES})
  target_include_directories(rollcd_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(rollcd_bench PRIVATE rollcd)
endif()

enable_testing()
# Every tests/test_*.c is one test program, run by ctest.
file(GLOB ROLLCD_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/test_*.c)
foreach(test_source ${ROLLCD_TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_include_directories(${test_name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${test_name} PRIVATE rollcd)
  add_test(NAME ${test_name} COMMAND ${test_name})
  # Tests that exercise the command or external readers find them here.
  set_tests_properties(${test_name} PROPERTIES ENVIRONMENT
    "ROLLCD_BIN=$<TARGET_FILE:rollcd_cli>;ROLLCD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 600)
endforeach()

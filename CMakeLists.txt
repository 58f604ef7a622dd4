cmake_minimum_required(VERSION 3.20)
# The release is written once, in include/rollcd/version.h.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/rollcd/version.h rollcd_version_line
     REGEX "^#define ROLLCD_VERSION_STRING \"[0-9]+\\.[0-9]+\\.[0-9]+\"$")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" rollcd_version "${rollcd_version_line}")
project(rollcd VERSION ${rollcd_version} LANGUAGES C)
include(GNUInstallDirs)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROLLCD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Werror)
# No fused multiply-adds unless written: the bitwise claims (the wide kernel
# equal to the scalar one, the same bits for every thread count, the golden
# test's checksums) need every product rounded. gcc's ISO C mode already
# contracts nothing; clang's default (the fuzz build) would.
add_compile_options(-ffp-contract=off)
add_compile_definitions(_DEFAULT_SOURCE _POSIX_C_SOURCE=200809L)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O2)
endif()
# The sanitizer build optimises at -O1, as AddressSanitizer's documentation
# advises for usable speed: at the Debug type's -O0 its suite took up to
# 13 minutes of the 15 the whole suite may take on 2 cores.
if(ROLLCD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer harnesses (fuzz/fuzz_*.c, scripts/fuzz.sh): everything is built
# with coverage instrumentation and the sanitizers, the harnesses also with
# libFuzzer's main.
option(ROLLCD_FUZZ "Build the libFuzzer harnesses fuzz/fuzz_*.c (clang only)" OFF)
if(ROLLCD_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROLLCD_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang -DROLLCD_FUZZ=ON")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The one Python interpreter (scripts/python.sh names it; -DROLLCD_PYTHON=
# another) of the tests and the Python package. The tests need numpy and
# h5py: without them the configuration stops here with the remedy, not an
# ImportError deep in a test (-DROLLCD_PYTHON_TESTS=OFF: no Python tests).
file(STRINGS ${PROJECT_SOURCE_DIR}/scripts/python.sh python_line REGEX "^ROLLCD_PYTHON=")
string(REGEX REPLACE "^ROLLCD_PYTHON=\\$\\{ROLLCD_PYTHON:-(.*)\\}$" "\\1" python_default "${python_line}")
set(ROLLCD_PYTHON "${python_default}" CACHE FILEPATH "The Python interpreter of the tests and the Python package")
option(ROLLCD_PYTHON_TESTS "Run the Python tests (tests/test_*.py), which need numpy and h5py" ON)
if(ROLLCD_PYTHON_TESTS)
  execute_process(COMMAND ${ROLLCD_PYTHON} -c "import numpy, h5py" RESULT_VARIABLE python_status
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT python_status EQUAL 0)
    message(FATAL_ERROR "ROLLCD_PYTHON (${ROLLCD_PYTHON}) cannot import numpy and h5py, which the tests and "
            "the Python package need: apt-get install python3-numpy python3-h5py (scripts/setup.sh does), "
            "or configure with -DROLLCD_PYTHON=an interpreter that has them, or -DROLLCD_PYTHON_TESTS=OFF")
  endif()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
# One library per layer of src/, each linking only the layers below it:
# util (headers only) < engine < analysis < lab < io < plot; the command
# (src/cli) sits on top. The lab is above the analysis because the experiment (a
# shear run and its measurements) reads its packings with it. `rollcd` is all of them. tests/test_layers.py checks, from
# the object files' symbols, that no layer calls a layer above it or beside
# it and that no two files call each other in a loop.
file(GLOB ROLLCD_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/rollcd/*.h)
add_library(rollcd_util INTERFACE)
target_include_directories(rollcd_util INTERFACE ${PROJECT_SOURCE_DIR}/include)
function(rollcd_layer layer)
  file(GLOB layer_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*.c)
  add_library(rollcd_${layer} STATIC ${layer_sources})
  target_include_directories(rollcd_${layer}
    PUBLIC ${PROJECT_SOURCE_DIR}/include
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(rollcd_${layer} PUBLIC ${ARGN})
endfunction()
rollcd_layer(engine rollcd_util m)
# The source revision (git commit, "-modified" with local changes) that
# rcdVersion_SourceRevision, `rollcd --version`, summary.json and a study
# case's log name.
add_custom_target(rollcd_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${PROJECT_BINARY_DIR}/generated/rollcd_revision.h -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/rollcd_revision.h)
add_dependencies(rollcd_engine rollcd_revision)
target_include_directories(rollcd_engine PRIVATE ${PROJECT_BINARY_DIR}/generated)
rollcd_layer(analysis rollcd_engine)
rollcd_layer(lab rollcd_analysis rollcd_engine)
rollcd_layer(io rollcd_lab rollcd_analysis rollcd_engine PkgConfig::HDF5 PkgConfig::INIH)
rollcd_layer(plot rollcd_io rollcd_analysis rollcd_engine)
add_library(rollcd INTERFACE)
target_link_libraries(rollcd INTERFACE rollcd_plot rollcd_io rollcd_lab rollcd_analysis rollcd_engine)
# OpenMP is optional: it runs the coloured NLGS variant on several threads
# (src/engine/contact_solver_coloured.c); without it that variant runs on one
# thread, with the same results. PRIVATE: only the engine's sources need the
# flag, and CMake still links the runtime into whatever links the engine's
# static library.
option(ROLLCD_OPENMP "Use OpenMP for the coloured solver variant when the compiler has it" ON)
if(ROLLCD_OPENMP)
  find_package(OpenMP COMPONENTS C)
endif()
if(ROLLCD_OPENMP AND OpenMP_C_FOUND)
  message(STATUS "OpenMP ${OpenMP_C_VERSION} found: the coloured solver runs on threads")
  target_link_libraries(rollcd_engine PRIVATE OpenMP::OpenMP_C)
else()
  message(STATUS "OpenMP off or not found: the coloured solver runs on one thread")
endif()

# The installed library: librollcd.a and librollcd.so.MAJOR (soname), both
# from one position-independent compile of every layer's sources. The layer
# libraries above stay the build's own: the command, tests and benchmarks
# link them, without position-independent code. Not in the sanitizer and
# fuzz builds, whose objects need their runtimes in every program linking
# them.
option(ROLLCD_LIBRARY "Build librollcd (static and shared) with its pkg-config file and CMake package" ON)
if(ROLLCD_LIBRARY AND NOT ROLLCD_SANITIZE AND NOT ROLLCD_FUZZ)
  set(ROLLCD_BUILDS_LIBRARY ON)
  set(library_sources "")
  foreach(layer engine analysis lab io plot)
    file(GLOB layer_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${layer}/*.c)
    list(APPEND library_sources ${layer_sources})
  endforeach()
  add_library(rollcd_library_objects OBJECT ${library_sources})
  set_target_properties(rollcd_library_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(rollcd_library_objects PRIVATE
    ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(rollcd_library_objects PRIVATE PkgConfig::HDF5 PkgConfig::INIH)
  add_dependencies(rollcd_library_objects rollcd_revision)
  add_library(rollcd_shared SHARED $<TARGET_OBJECTS:rollcd_library_objects>)
  add_library(rollcd_static STATIC $<TARGET_OBJECTS:rollcd_library_objects>)
  set_target_properties(rollcd_shared PROPERTIES OUTPUT_NAME rollcd EXPORT_NAME rollcd
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  set_target_properties(rollcd_static PROPERTIES OUTPUT_NAME rollcd EXPORT_NAME rollcd_static)
  foreach(library rollcd_shared rollcd_static)
    target_include_directories(${library} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  endforeach()
  # The shared library carries its dependencies (DT_NEEDED); the static one
  # hands them on to whatever links it.
  target_link_libraries(rollcd_shared PRIVATE PkgConfig::HDF5 PkgConfig::INIH PUBLIC m)
  target_link_libraries(rollcd_static INTERFACE PkgConfig::HDF5 PkgConfig::INIH m)
  set(ROLLCD_PC_OPENMP "")
  set(ROLLCD_PACKAGE_OPENMP OFF)
  if(ROLLCD_OPENMP AND OpenMP_C_FOUND)
    target_link_libraries(rollcd_library_objects PRIVATE OpenMP::OpenMP_C)
    target_link_libraries(rollcd_shared PRIVATE OpenMP::OpenMP_C)
    target_link_libraries(rollcd_static INTERFACE OpenMP::OpenMP_C)
    set(ROLLCD_PC_OPENMP "${OpenMP_C_FLAGS}")
    set(ROLLCD_PACKAGE_OPENMP ON)
  endif()
  install(TARGETS rollcd_shared rollcd_static EXPORT rollcdTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${ROLLCD_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rollcd)
  # pkg-config: relocatable (the prefix is found from the file's own
  # place), with the run path, so that a program built with
  # `pkg-config --cflags --libs rollcd` runs from any prefix as it is.
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(ROLLCD_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  else()
    string(REGEX REPLACE "[^/]+" ".." pc_up "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
    set(ROLLCD_PC_PREFIX "\${pcfiledir}/${pc_up}")
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/cmake/rollcd.pc.in ${PROJECT_BINARY_DIR}/rollcd.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/rollcd.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  # CMake: find_package(rollcd) gives rollcd::rollcd (shared) and
  # rollcd::rollcd_static.
  include(CMakePackageConfigHelpers)
  set(ROLLCD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rollcd)
  install(EXPORT rollcdTargets NAMESPACE rollcd:: DESTINATION ${ROLLCD_CMAKE_DIR})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rollcdConfig.cmake.in
    ${PROJECT_BINARY_DIR}/rollcdConfig.cmake INSTALL_DESTINATION ${ROLLCD_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/rollcdConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/rollcdConfig.cmake ${PROJECT_BINARY_DIR}/rollcdConfigVersion.cmake
    DESTINATION ${ROLLCD_CMAKE_DIR})
  # The Python package, where the interpreter looks under the prefix
  # (Debian's python3: PREFIX/lib/python3.X/dist-packages, on its path for
  # /usr/local), with the installed library's path recorded beside it.
  execute_process(COMMAND ${ROLLCD_PYTHON} -c
    "import sys; print('lib/python%d.%d/%s' % (sys.version_info[0], sys.version_info[1], 'dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages'))"
    OUTPUT_VARIABLE python_site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE python_site_status ERROR_QUIET)
  if(NOT python_site_status EQUAL 0 OR python_site STREQUAL "")
    set(python_site "lib/python3/dist-packages")
  endif()
  set(ROLLCD_PYTHON_INSTALL_DIR "${python_site}" CACHE STRING "Where the Python package goes, under the prefix")
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/rollcd DESTINATION ${ROLLCD_PYTHON_INSTALL_DIR}
    PATTERN "__pycache__" EXCLUDE PATTERN "_installed.py" EXCLUDE)
  install(CODE "file(WRITE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${ROLLCD_PYTHON_INSTALL_DIR}/rollcd/_installed.py\"
    \"# Written by cmake --install: the library this package was installed with.\\nLIBRARY = \\\"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/librollcd.so.${PROJECT_VERSION_MAJOR}\\\"\\n\")")
else()
  set(ROLLCD_BUILDS_LIBRARY OFF)
endif()

file(GLOB ROLLCD_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.c)
add_executable(rollcd_cli ${ROLLCD_CLI_SOURCES})
set_target_properties(rollcd_cli PROPERTIES OUTPUT_NAME rollcd)
target_include_directories(rollcd_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rollcd_cli PRIVATE rollcd PkgConfig::CJSON)
install(TARGETS rollcd_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# MPI is optional: without it `rollcd sweep` runs its local pool and Slurm
# arrays, and only `mpirun ... rollcd sweep` is refused (src/cli/sweep_mpi.c).
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  target_compile_definitions(rollcd_cli PRIVATE ROLLCD_HAVE_MPI)
  target_link_libraries(rollcd_cli PRIVATE MPI::MPI_C)
endif()

add_executable(rollcd_bench ${PROJECT_SOURCE_DIR}/bench/bench.c)
target_include_directories(rollcd_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rollcd_bench PRIVATE rollcd)

add_executable(rollcd_bench_quasistatic ${PROJECT_SOURCE_DIR}/bench/quasistatic/quasistatic.c)
target_link_libraries(rollcd_bench_quasistatic PRIVATE rollcd)

add_executable(rollcd_step_log ${PROJECT_SOURCE_DIR}/bench/step_log.c)
target_link_libraries(rollcd_step_log PRIVATE rollcd)

add_executable(rollcd_frozen_step ${PROJECT_SOURCE_DIR}/bench/variants/frozen_step.c)
target_link_libraries(rollcd_frozen_step PRIVATE rollcd)

# Optional: rollcd's NLGS against Siconos numerics' 2D NSGS on the same
# stored problems (bench/siconos_compare.c), built only where Siconos is
# installed (Debian: libsiconos-numerics-dev; not required by setup.sh).
find_path(SICONOS_NUMERICS_INCLUDE_DIR FrictionContactProblem.h PATH_SUFFIXES siconos/numerics)
find_path(SICONOS_CONFIG_INCLUDE_DIR SiconosConfig.h PATH_SUFFIXES siconos)
find_path(SICONOS_CSPARSE_INCLUDE_DIR cs.h PATH_SUFFIXES suitesparse)
find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
if(SICONOS_NUMERICS_INCLUDE_DIR AND SICONOS_CONFIG_INCLUDE_DIR AND SICONOS_CSPARSE_INCLUDE_DIR
   AND SICONOS_NUMERICS_LIBRARY AND EXISTS ${PROJECT_SOURCE_DIR}/bench/siconos_compare.c)
  message(STATUS "Siconos numerics found: building siconos_compare and newton_compare")
  add_executable(siconos_compare ${PROJECT_SOURCE_DIR}/bench/siconos_compare.c)
  target_include_directories(siconos_compare PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # SYSTEM: Siconos's headers do not build warning-free with -Wextra -Werror.
  target_include_directories(siconos_compare SYSTEM PRIVATE
    ${SICONOS_NUMERICS_INCLUDE_DIR} ${SICONOS_CONFIG_INCLUDE_DIR} ${SICONOS_CSPARSE_INCLUDE_DIR})
  target_link_libraries(siconos_compare PRIVATE rollcd ${SICONOS_NUMERICS_LIBRARY})
  # Siconos's nonsmooth Newton (Alart-Curnier) on rollcd's problems, and
  # CHOLMOD's factorisation time of W (bench/newton/README.md).
  find_library(CHOLMOD_LIBRARY cholmod)
  if(CHOLMOD_LIBRARY)
    add_executable(newton_compare ${PROJECT_SOURCE_DIR}/bench/newton/newton_compare.c)
    target_include_directories(newton_compare PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_include_directories(newton_compare SYSTEM PRIVATE
      ${SICONOS_NUMERICS_INCLUDE_DIR} ${SICONOS_CONFIG_INCLUDE_DIR} ${SICONOS_CSPARSE_INCLUDE_DIR})
    target_link_libraries(newton_compare PRIVATE rollcd ${SICONOS_NUMERICS_LIBRARY} ${CHOLMOD_LIBRARY})
  endif()
else()
  message(STATUS "Siconos numerics not found: siconos_compare is not built")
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
    "ROLLCD_BIN=$<TARGET_FILE:rollcd_cli>;ROLLCD_SOURCE_DIR=${PROJECT_SOURCE_DIR};ROLLCD_BUILD_DIR=${CMAKE_BINARY_DIR};ROLLCD_PYTHON=${ROLLCD_PYTHON}")
  # Exit status 77: skipped (data or a tool the test needs is missing).
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()
# test_solver_coloured also steps worlds from inside a parallel region of its own.
if(ROLLCD_OPENMP AND OpenMP_C_FOUND)
  target_link_libraries(test_solver_coloured PRIVATE OpenMP::OpenMP_C)
endif()

# Every tests/test_*.py is a Python test (stdlib, numpy, h5py) of the
# command, the installed library or the Python package, run by the one
# interpreter (scripts/python.sh); exit status 77 means skipped (a tool it
# needs is missing). With the shared library built, ROLLCD_LIBRARY and
# PYTHONPATH point the package (python/rollcd) at it.
set(python_environment "")
if(ROLLCD_BUILDS_LIBRARY)
  set(python_environment ";ROLLCD_LIBRARY=$<TARGET_FILE:rollcd_shared>;PYTHONPATH=${PROJECT_SOURCE_DIR}/python")
endif()
if(ROLLCD_PYTHON_TESTS)
file(GLOB ROLLCD_PYTHON_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/test_*.py)
foreach(test_script ${ROLLCD_PYTHON_TESTS})
  get_filename_component(test_name ${test_script} NAME_WE)
  add_test(NAME ${test_name} COMMAND ${ROLLCD_PYTHON} ${test_script})
  set_tests_properties(${test_name} PROPERTIES ENVIRONMENT
    "ROLLCD_BIN=$<TARGET_FILE:rollcd_cli>;ROLLCD_FROZEN_STEP_BIN=$<TARGET_FILE:rollcd_frozen_step>;ROLLCD_QUASISTATIC_BIN=$<TARGET_FILE:rollcd_bench_quasistatic>;ROLLCD_SOURCE_DIR=${PROJECT_SOURCE_DIR};ROLLCD_BUILD_DIR=${CMAKE_BINARY_DIR};ROLLCD_PYTHON=${ROLLCD_PYTHON}${python_environment}"
    TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()
endif()
# Valgrind cannot run a binary built with AddressSanitizer.
if(TEST test_valgrind_shear AND (ROLLCD_SANITIZE OR ROLLCD_FUZZ))
  set_tests_properties(test_valgrind_shear PROPERTIES DISABLED TRUE)
endif()

# Each fuzz/fuzz_NAME.c defines LLVMFuzzerTestOneInput for one reader, with
# its corpus in fuzz/corpus/NAME/. Every build replays that corpus through
# the harness with a plain driver (fuzz/replay.c, no libFuzzer needed), so
# the release and sanitizer suites run every input the fuzzer ever kept;
# with ROLLCD_FUZZ the harness is also a libFuzzer program (fuzz_NAME).
file(GLOB ROLLCD_FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/fuzz_*.c)
foreach(fuzz_source ${ROLLCD_FUZZ_SOURCES})
  get_filename_component(fuzz_name ${fuzz_source} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" corpus_name ${fuzz_name})
  add_executable(replay_${corpus_name} ${fuzz_source} ${PROJECT_SOURCE_DIR}/fuzz/replay.c)
  target_include_directories(replay_${corpus_name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(replay_${corpus_name} PRIVATE rollcd)
  add_test(NAME fuzz_replay_${corpus_name}
           COMMAND replay_${corpus_name} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${corpus_name})
  set_tests_properties(fuzz_replay_${corpus_name} PROPERTIES TIMEOUT 600)
  if(ROLLCD_FUZZ)
    add_executable(${fuzz_name} ${fuzz_source})
    target_include_directories(${fuzz_name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${fuzz_name} PRIVATE rollcd)
    target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

# The sweep's runs go through mpirun too where rollcd was built with MPI.
if(TEST test_sweep_runs)
  if(MPI_C_FOUND)
    set_property(TEST test_sweep_runs APPEND PROPERTY ENVIRONMENT "ROLLCD_HAVE_MPI=1")
  else()
    set_property(TEST test_sweep_runs APPEND PROPERTY ENVIRONMENT "ROLLCD_HAVE_MPI=0")
  endif()
endif()

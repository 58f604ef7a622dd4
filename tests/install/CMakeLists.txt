# A project of a user's own on an installed rollcd (tests/test_installed_library.py):
#   cmake -S tests/install -B B -DCMAKE_PREFIX_PATH=PREFIX -DEXAMPLE=examples/c/settled_packing.c
cmake_minimum_required(VERSION 3.20)
project(rollcd_user LANGUAGES C)
find_package(rollcd 0.2 REQUIRED)
add_executable(settled_packing_shared ${EXAMPLE})
target_link_libraries(settled_packing_shared PRIVATE rollcd::rollcd)
add_executable(settled_packing_static ${EXAMPLE})
target_link_libraries(settled_packing_static PRIVATE rollcd::rollcd_static)

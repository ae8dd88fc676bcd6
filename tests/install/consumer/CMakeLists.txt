# A project of a user of the installed toolkit: find_package(fgc) and one online compensator
# update (tests/install/check_install.sh builds it against a fresh install prefix).
cmake_minimum_required(VERSION 3.20)
project(fgc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(fgc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fgc::fgc)
target_compile_definitions(consumer PRIVATE FGC_ROBOT="${FGC_DATADIR}/robots/ef1.yaml")

# A minimal project that uses an installed modyn through find_package, as a
# user's project would. scripts/test.sh builds and runs it against
# `cmake --install build --prefix <tmp>` with CMAKE_PREFIX_PATH=<tmp>.
cmake_minimum_required(VERSION 3.20)
project(modyn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(modyn 0.1 REQUIRED)

add_executable(modyn_consumer main.cpp)
target_link_libraries(modyn_consumer PRIVATE modyn::modyn)

enable_testing()
add_test(NAME modyn_consumer COMMAND modyn_consumer)

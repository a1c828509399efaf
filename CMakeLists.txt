cmake_minimum_required(VERSION 3.18)
# C is enabled because Debian's PCL pulls VTK, whose CMake config needs MPI's C target (DESIGN.md).
project(knowbot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(KNOWBOT_BUILD_TESTS "Build the C++ unit tests (ctest)" ON)
option(KNOWBOT_BUILD_BENCH "Build the C++ benchmark binaries" ON)
option(KNOWBOT_BUILD_PYTHON "Build the pybind11 extension knowbot._core" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

# ---- C++ core: one static library per module ------------------------------------------------
add_library(knowbot_gridmap STATIC
  cpp/gridmap/image_io.cpp
  cpp/gridmap/occupancy.cpp
  cpp/gridmap/walls.cpp
  cpp/gridmap/cells.cpp
  cpp/gridmap/objects.cpp
  cpp/gridmap/areas.cpp
  cpp/gridmap/topology.cpp
  cpp/gridmap/builder.cpp)
target_include_directories(knowbot_gridmap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_link_libraries(knowbot_gridmap PUBLIC Eigen3::Eigen PRIVATE ${OpenCV_LIBS})
target_compile_options(knowbot_gridmap PRIVATE -Wall -Wextra)

add_library(knowbot_petri STATIC
  cpp/petri/net.cpp
  cpp/petri/machine.cpp
  cpp/petri/analysis.cpp)
target_include_directories(knowbot_petri PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_compile_options(knowbot_petri PRIVATE -Wall -Wextra)

add_library(knowbot_tasks STATIC
  cpp/tasks/forest.cpp
  cpp/tasks/miner.cpp)
target_include_directories(knowbot_tasks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_compile_options(knowbot_tasks PRIVATE -Wall -Wextra)

# ---- Python extension ------------------------------------------------------------------------
if(KNOWBOT_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core MODULE bindings/module.cpp bindings/gridmap.cpp bindings/petri.cpp
                    bindings/tasks.cpp)
  target_link_libraries(_core PRIVATE knowbot_gridmap knowbot_petri knowbot_tasks)
  install(TARGETS _core LIBRARY DESTINATION knowbot)
  # the knowledge base's Prolog files travel with the package (knowbot.kb looks beside it)
  install(DIRECTORY prolog/ DESTINATION knowbot/prolog FILES_MATCHING PATTERN "*.pl")
endif()

# ---- Tests and benchmarks --------------------------------------------------------------------
if(KNOWBOT_BUILD_TESTS)
  enable_testing()
  add_executable(test_gridmap tests/cpp/test_gridmap.cpp)
  target_link_libraries(test_gridmap PRIVATE knowbot_gridmap)
  add_test(NAME gridmap COMMAND test_gridmap)
  add_executable(test_petri tests/cpp/test_petri.cpp)
  target_link_libraries(test_petri PRIVATE knowbot_petri)
  add_test(NAME petri COMMAND test_petri)
  add_executable(test_tasks tests/cpp/test_tasks.cpp)
  target_link_libraries(test_tasks PRIVATE knowbot_tasks)
  add_test(NAME tasks COMMAND test_tasks)
endif()

if(KNOWBOT_BUILD_BENCH)
  add_executable(bench_gridmap bench/bench_gridmap.cpp)
  target_link_libraries(bench_gridmap PRIVATE knowbot_gridmap)
endif()

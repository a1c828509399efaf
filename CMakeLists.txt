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
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d flann calib3d)
# Debian's PCL pulls VTK, whose CMake config needs MPI's C target: find MPI first (DESIGN.md build notes).
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common io sample_consensus segmentation)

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

find_package(ompl REQUIRED)
add_library(knowbot_planning STATIC cpp/planning/planner.cpp)
target_include_directories(knowbot_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(knowbot_planning PRIVATE ${OMPL_LIBRARIES} ${OpenCV_LIBS})
target_compile_options(knowbot_planning PRIVATE -Wall -Wextra)
# Perception (laser-pointer tagging, thesis §3.3.1): PCL only in pcd_io.cpp and planes.cpp.
add_library(knowbot_perception STATIC
  cpp/perception/frame.cpp
  cpp/perception/pcd_io.cpp
  cpp/perception/background.cpp
  cpp/perception/dot.cpp
  cpp/perception/planes.cpp
  cpp/perception/segmentation.cpp
  cpp/perception/measures.cpp
  cpp/perception/recognition.cpp
  cpp/perception/tagger.cpp)
target_include_directories(knowbot_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_include_directories(knowbot_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(knowbot_perception PRIVATE ${PCL_DEFINITIONS})
# Only the PCL libraries used (PCL_LIBRARIES would also link VTK and the grabbers into _core).
target_link_libraries(knowbot_perception PUBLIC Eigen3::Eigen PRIVATE ${OpenCV_LIBS} ${PCL_COMMON_LIBRARIES}
                      ${PCL_IO_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES})
# -fno-trapping-math lets GCC vectorise the branch-free float loops (no FP exception traps are used).
target_compile_options(knowbot_perception PRIVATE -Wall -Wextra -fno-trapping-math)

# The simulated RGB-D camera (boxes and cylinders, laser dot, depth noise): used by the experiments and the
# simulated robot.
add_library(knowbot_sim STATIC
  cpp/sim/camera.cpp)
target_include_directories(knowbot_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_link_libraries(knowbot_sim PUBLIC Eigen3::Eigen knowbot_perception PRIVATE ${OpenCV_LIBS})
target_compile_options(knowbot_sim PRIVATE -Wall -Wextra)
add_library(knowbot_tasks STATIC
  cpp/tasks/forest.cpp
  cpp/tasks/miner.cpp)
target_include_directories(knowbot_tasks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_compile_options(knowbot_tasks PRIVATE -Wall -Wextra)
# The recogniser's phone loop (rejection test) on the grammar pass's senone scores: no dependencies.
add_library(knowbot_speech STATIC cpp/speech/phone_loop.cpp)
target_include_directories(knowbot_speech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_compile_options(knowbot_speech PRIVATE -Wall -Wextra)

# ---- Python extension ------------------------------------------------------------------------
if(KNOWBOT_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core MODULE bindings/module.cpp bindings/gridmap.cpp bindings/petri.cpp
                      bindings/planning.cpp bindings/perception.cpp bindings/sim.cpp bindings/tasks.cpp
                      bindings/speech.cpp)
  target_link_libraries(_core PRIVATE knowbot_gridmap knowbot_petri knowbot_planning knowbot_perception knowbot_sim
                        knowbot_tasks knowbot_speech)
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
  add_executable(test_planning tests/cpp/test_planning.cpp)
  target_link_libraries(test_planning PRIVATE knowbot_planning)
  add_test(NAME planning COMMAND test_planning)
  add_executable(test_perception tests/cpp/test_perception.cpp)
  target_link_libraries(test_perception PRIVATE knowbot_perception knowbot_sim)
  add_test(NAME perception COMMAND test_perception WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_executable(test_tasks tests/cpp/test_tasks.cpp)
  target_link_libraries(test_tasks PRIVATE knowbot_tasks)
  add_test(NAME tasks COMMAND test_tasks)
  add_executable(test_speech tests/cpp/test_speech.cpp)
  target_link_libraries(test_speech PRIVATE knowbot_speech)
  add_test(NAME speech COMMAND test_speech)
endif()

if(KNOWBOT_BUILD_BENCH)
  add_executable(bench_gridmap bench/bench_gridmap.cpp)
  target_link_libraries(bench_gridmap PRIVATE knowbot_gridmap)
  add_executable(bench_perception bench/bench_perception.cpp)
  target_link_libraries(bench_perception PRIVATE knowbot_perception knowbot_sim)
endif()

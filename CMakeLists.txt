cmake_minimum_required(VERSION 3.20)
project(twip VERSION 0.1.0 LANGUAGES CXX C Fortran)

# Simbody 3.7's headers do not compile as C++20.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ---------------------------------------------------------------- hardening options
# TWIP_SANITIZE: OFF, or a -fsanitize= list such as "address,undefined". Applies to every
# C/C++ target (library, CLI, tests, bench, fuzz targets) at compile and link time; any UB
# report aborts (-fno-sanitize-recover). Prebuilt Debian libraries (Simbody, yaml-cpp,
# SLICOT, ...) stay uninstrumented. See README "Hardening".
set(TWIP_SANITIZE "OFF" CACHE STRING "OFF, or sanitizers to build with, e.g. address,undefined")
# TWIP_FUZZ: libFuzzer targets under fuzz/ (needs clang; see tools/fuzz.sh).
option(TWIP_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
if(TWIP_SANITIZE AND NOT TWIP_SANITIZE STREQUAL "OFF")
  set(_twip_san_flags -fsanitize=${TWIP_SANITIZE} -fno-omit-frame-pointer)
  if(TWIP_SANITIZE MATCHES "undefined")
    list(APPEND _twip_san_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:${_twip_san_flags}>")
  add_link_options("-fsanitize=${TWIP_SANITIZE}")
  message(STATUS "twip: sanitizers ${TWIP_SANITIZE}")
endif()
if(TWIP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TWIP_FUZZ needs clang's libFuzzer: configure with "
                        "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 (tools/fuzz.sh)")
  endif()
  if(NOT TWIP_SANITIZE OR TWIP_SANITIZE STREQUAL "OFF")
    message(WARNING "TWIP_FUZZ without TWIP_SANITIZE finds crashes only; use address,undefined")
  endif()
  # Coverage instrumentation for everything we compile; the targets link libFuzzer's main.
  add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:-fsanitize=fuzzer-no-link>")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Simbody REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost REQUIRED)            # header-only: Boost.Odeint
find_package(LAPACK REQUIRED)
find_package(BLAS REQUIRED)
find_package(Threads REQUIRED)
find_library(SLICOT_LIBRARY NAMES slicot REQUIRED)
# MuJoCo 2.2.2 from Debian's libmujoco-dev (the `mujoco` model): mujoco/mujoco.h, libmujoco.so.
find_path(MUJOCO_INCLUDE_DIR NAMES mujoco/mujoco.h REQUIRED)
# Exports (docs/io.md): .mat v5 through libmatio-dev, the .npz zip's CRC-32 from zlib1g-dev.
find_library(MATIO_LIBRARY NAMES matio REQUIRED)
find_path(MATIO_INCLUDE_DIR NAMES matio.h REQUIRED)  # in the default include path on Debian
find_package(ZLIB REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)

# ---------------------------------------------------------------- library
file(GLOB_RECURSE TWIP_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER TWIP_SOURCES EXCLUDE REGEX "src/(cli|python)/.*")
add_library(twip_lib ${TWIP_SOURCES})
set_target_properties(twip_lib PROPERTIES OUTPUT_NAME twip)
add_library(twip::twip ALIAS twip_lib)
target_include_directories(twip_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(twip_lib PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(twip_lib PRIVATE
  TWIP_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/src/io/plot_results.py"
  TWIP_ANIMATE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/src/io/animate.py")
# The version the trajectory sidecars record (only results.cpp needs it).
set_source_files_properties(src/io/results.cpp PROPERTIES COMPILE_DEFINITIONS TWIP_VERSION="${PROJECT_VERSION}")
target_link_libraries(twip_lib
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${Simbody_LIBRARIES} yaml-cpp Boost::boost
          ${SLICOT_LIBRARY} LAPACK::LAPACK BLAS::BLAS gfortran Threads::Threads
          ${MUJOCO_LIBRARY} ${MATIO_LIBRARY} ZLIB::ZLIB)
target_include_directories(twip_lib PRIVATE ${Simbody_INCLUDE_DIR} ${MUJOCO_INCLUDE_DIR})

# Debian's Simbody is built without NDEBUG and StateImpl.h changes layout under
# NDEBUG: every translation unit that includes Simbody must be compiled with
# NDEBUG undefined, or realize() crashes. Those sources live in src/models/full/.
file(GLOB TWIP_SIMBODY_SOURCES CONFIGURE_DEPENDS src/models/full/*.cpp)
if(TWIP_SIMBODY_SOURCES)
  set_source_files_properties(${TWIP_SIMBODY_SOURCES} PROPERTIES COMPILE_OPTIONS "-UNDEBUG")
endif()

# ---------------------------------------------------------------- CLI
file(GLOB TWIP_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(twip ${TWIP_CLI_SOURCES})
target_link_libraries(twip PRIVATE twip_lib nlohmann_json::nlohmann_json)
target_compile_definitions(twip PRIVATE TWIP_ANIMATE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/src/io/animate.py")
target_compile_options(twip PRIVATE -Wall -Wextra)

# ---------------------------------------------------------------- tests
include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB TWIP_TESTS CONFIGURE_DEPENDS tests/test_*.cpp)
  add_executable(twip_tests ${TWIP_TESTS})
  target_link_libraries(twip_tests PRIVATE twip_lib GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json yaml-cpp)
  target_compile_definitions(twip_tests PRIVATE
    TWIP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    TWIP_CLI="$<TARGET_FILE:twip>")
  add_dependencies(twip_tests twip)
  # tests/test_exports.cpp: a real URDF parser (liburdfdom-dev) and MuJoCo load the exports.
  find_library(URDFDOM_MODEL_LIBRARY NAMES urdfdom_model REQUIRED)
  find_path(URDFDOM_INCLUDE_DIR NAMES urdf_parser/urdf_parser.h REQUIRED)  # /usr/include
  target_link_libraries(twip_tests PRIVATE ${URDFDOM_MODEL_LIBRARY} ${MUJOCO_LIBRARY})
  set_source_files_properties(tests/test_exports.cpp PROPERTIES
    COMPILE_DEFINITIONS TWIP_EXPECTED_VERSION="${PROJECT_VERSION}")
  # Sanitized code runs several times slower (the CLI study tests spawn it): a longer limit
  # there, so a timeout means a hang rather than instrumentation cost.
  if(TWIP_SANITIZE)
    set(TWIP_TEST_TIMEOUT 1500)
  else()
    set(TWIP_TEST_TIMEOUT 300)
  endif()
  # The tests' CLI subprocesses get an alarm below this limit, so a hung child is killed with
  # its output shown rather than the whole test timing out silently.
  target_compile_definitions(twip_tests PRIVATE TWIP_TEST_TIMEOUT=${TWIP_TEST_TIMEOUT})
  gtest_discover_tests(twip_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT ${TWIP_TEST_TIMEOUT})
  # A real Slurm job array (tests/slurm/run_slurm_study.sh): skipped (77) where Slurm cannot
  # start here (not root, packages missing), with the reason in its output.
  add_test(NAME slurm.JobArrayMergesToTheUnshardedBytes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm/run_slurm_study.sh $<TARGET_FILE:twip>
                   ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(slurm.JobArrayMergesToTheUnshardedBytes PROPERTIES
    LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT ${TWIP_TEST_TIMEOUT} RESOURCE_LOCK slurm)
endif()

# ---------------------------------------------------------------- Python module (src/python)
# twip's NumPy API: build/python/twip (PYTHONPATH=build/python), docs/python.md. Off under
# sanitizers: an uninstrumented python3 cannot load an ASan-instrumented extension.
if(TWIP_SANITIZE AND NOT TWIP_SANITIZE STREQUAL "OFF")
  set(_twip_python_default OFF)
else()
  set(_twip_python_default ON)
endif()
option(TWIP_PYTHON "Build the Python module twip (pybind11, /usr/bin/python3)" ${_twip_python_default})
if(TWIP_PYTHON)
  add_subdirectory(src/python)
endif()

# ---------------------------------------------------------------- benchmark
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB TWIP_BENCH CONFIGURE_DEPENDS bench/*.cpp)
  add_executable(twip_bench ${TWIP_BENCH})
  target_link_libraries(twip_bench PRIVATE twip_lib benchmark::benchmark)
  target_compile_definitions(twip_bench PRIVATE
    TWIP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" TWIP_CLI="$<TARGET_FILE:twip>")
  add_dependencies(twip_bench twip)
endif()

# ---------------------------------------------------------------- fuzz targets
if(TWIP_FUZZ)
  foreach(target fuzz_robot_params fuzz_experiment_file fuzz_gain_file)
    add_executable(${target} fuzz/${target}.cpp)
    target_link_libraries(${target} PRIVATE twip_lib)
    target_compile_definitions(${target} PRIVATE TWIP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

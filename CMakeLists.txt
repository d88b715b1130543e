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
  # Executables not position-independent: an instrumented PIE `twip` (200+ MB) spends most of
  # its 0.45 s start applying 2 million relative relocations, and the tests start it thousands
  # of times; linked -no-pie the relocations are resolved at link time.
  add_link_options("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>")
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
# The generic libblas/liblapack (the system's alternatives): with libatlas-base-dev installed
# (libceres-dev depends on it) FindBLAS would otherwise choose ATLAS's libf77blas.
set(BLA_VENDOR Generic)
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
# Grey-box identification (src/identification/, docs/identification.md): Debian's libceres-dev.
find_package(Ceres REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)

# ---------------------------------------------------------------- library
include(GNUInstallDirs)
# The version, derived once (cmake/twip_version.cmake: git describe, else PROJECT_VERSION) into
# one generated source defining twip::version(), refreshed before every build.
set(TWIP_VERSION_SOURCE ${PROJECT_BINARY_DIR}/generated/twip_version.cpp)
set(_twip_version_command ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DFALLBACK=${PROJECT_VERSION} -DOUTPUT=${TWIP_VERSION_SOURCE}
    -P ${PROJECT_SOURCE_DIR}/cmake/twip_version.cmake)
execute_process(COMMAND ${_twip_version_command})
add_custom_target(twip_version COMMAND ${_twip_version_command}
                  BYPRODUCTS ${TWIP_VERSION_SOURCE} COMMENT "twip version (git describe)")
file(STRINGS ${TWIP_VERSION_SOURCE} _twip_version_line REGEX "return \"")
string(REGEX REPLACE ".*return \"([^\"]*)\".*" "\\1" TWIP_FULL_VERSION "${_twip_version_line}")

# The viewer's and report.html's front end (docs/viewer.md): three.js, uPlot, marked from the npm
# registry (web/package-lock.json, installed by .ci/setup's `npm ci` in web/) and web/viewer/,
# web/report/, compiled into the library as one generated source.
set(TWIP_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
set(TWIP_WEB_LIBS ${TWIP_WEB_DIR}/node_modules/three/build/three.module.min.js
    ${TWIP_WEB_DIR}/node_modules/uplot/dist/uPlot.iife.min.js ${TWIP_WEB_DIR}/node_modules/uplot/dist/uPlot.min.css
    ${TWIP_WEB_DIR}/node_modules/marked/marked.min.js)
foreach(_lib ${TWIP_WEB_LIBS})
  if(NOT EXISTS ${_lib})
    message(FATAL_ERROR "twip: ${_lib} is missing: the viewer's libraries are not installed. "
                        "Run .ci/setup, or `npm ci` in ${TWIP_WEB_DIR}.")
  endif()
endforeach()
file(GLOB _twip_web_own CONFIGURE_DEPENDS web/viewer/* web/report/*)
set(TWIP_WEB_SOURCE ${PROJECT_BINARY_DIR}/generated/viewer_assets.cpp)
list(GET TWIP_WEB_LIBS 0 _three)
list(GET TWIP_WEB_LIBS 1 _uplot_js)
list(GET TWIP_WEB_LIBS 2 _uplot_css)
list(GET TWIP_WEB_LIBS 3 _marked)
add_custom_command(OUTPUT ${TWIP_WEB_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${TWIP_WEB_SOURCE} -DTHREE=${_three} -DUPLOT_JS=${_uplot_js}
          -DUPLOT_CSS=${_uplot_css} -DMARKED_JS=${_marked} -DWEB_DIR=${TWIP_WEB_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/twip_web_assets.cmake
  DEPENDS ${TWIP_WEB_LIBS} ${_twip_web_own} ${PROJECT_SOURCE_DIR}/cmake/twip_web_assets.cmake
  COMMENT "twip: embedding the viewer's web assets")

file(GLOB_RECURSE TWIP_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER TWIP_SOURCES EXCLUDE REGEX "src/(cli|python)/.*")
add_library(twip_lib ${TWIP_SOURCES} ${TWIP_VERSION_SOURCE} ${TWIP_WEB_SOURCE})
# The generated source includes src/io/viewer_assets.hpp.
set_source_files_properties(${TWIP_WEB_SOURCE} PROPERTIES INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}/src/io)
add_dependencies(twip_lib twip_version)
# EXPORT_NAME: installed as twip::twip (twipConfig.cmake), the name the ALIAS gives in-tree.
set_target_properties(twip_lib PROPERTIES OUTPUT_NAME twip EXPORT_NAME twip
                      POSITION_INDEPENDENT_CODE ON)
add_library(twip::twip ALIAS twip_lib)
target_include_directories(twip_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(twip_lib PRIVATE -Wall -Wextra -Wpedantic)
# The helper scripts (plot_results.py, animate.py, ...) in the source tree; an installed twip
# finds its own copy first (twip/io/script_path.hpp).
set_source_files_properties(src/io/script_path.cpp PROPERTIES
  COMPILE_DEFINITIONS TWIP_SOURCE_SCRIPT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/src/io")
# Debian's libceres.a was built against ATLAS: its link interface brings libf77blas, which
# exports the Fortran BLAS too, and would then be the executables' first BLAS, changing SLICOT's
# numbers (tests/test_bad_inputs.cpp design_q_overflow saw it). The reference LAPACK and BLAS
# are kept first in every executable's libraries (.ci/setup keeps them the system's as well).
# One raw flag: CMake would move library items of the same path behind Ceres' ones.
target_link_libraries(twip_lib PUBLIC "-Wl,--push-state,--no-as-needed,-llapack,-lblas,--pop-state")
target_link_libraries(twip_lib
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE ${Simbody_LIBRARIES} Boost::boost
          ${SLICOT_LIBRARY} LAPACK::LAPACK BLAS::BLAS gfortran Threads::Threads
          ${MUJOCO_LIBRARY} ${MATIO_LIBRARY} ZLIB::ZLIB Ceres::ceres ${CMAKE_DL_LIBS})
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
target_compile_options(twip PRIVATE -Wall -Wextra)

# ---------------------------------------------------------------- install (docs/packaging.md)
# cmake --install build --prefix P: P/bin/twip, P/lib/libtwip.a, P/include/twip/,
# P/lib/cmake/twip/ (twipConfig.cmake: find_package(twip) -> twip::twip), P/lib/pkgconfig/twip.pc,
# P/share/twip/scripts/ (the report's and animate's helper scripts), P/share/doc/twip/, and the
# Python module (src/python/CMakeLists.txt). Components: runtime (the command, the Python
# module, the scripts) and dev (library, headers, CMake and pkg-config files): the two Debian
# packages twip and libtwip-dev (cpack -G DEB).
# Installing (make install, cpack) does not build first: it installs what was built. cpack in
# the package tests would otherwise rebuild (and relink) the tree under the tests running
# beside it whenever a source changed since the build.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
install(TARGETS twip RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(TARGETS twip_lib EXPORT twipTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/twip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(FILES src/io/plot_results.py src/io/plot_margins.py src/io/plot_figure.py src/io/animate.py src/io/script_exit.py
              src/io/run_columns.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/twip/scripts COMPONENT runtime)
install(FILES LICENSE README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
# Debian's place for the licence of each package (/usr/share/doc/PACKAGE/copyright).
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright COMPONENT runtime)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/libtwip-dev RENAME copyright
        COMPONENT dev)
install(DIRECTORY models experiments DESTINATION ${CMAKE_INSTALL_DATADIR}/twip COMPONENT runtime)
set(TWIP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/twip)
install(EXPORT twipTargets NAMESPACE twip:: DESTINATION ${TWIP_CMAKE_DIR} COMPONENT dev)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/twipConfig.cmake.in ${PROJECT_BINARY_DIR}/twipConfig.cmake
                              INSTALL_DESTINATION ${TWIP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/twipConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/twipConfig.cmake ${PROJECT_BINARY_DIR}/twipConfigVersion.cmake
        DESTINATION ${TWIP_CMAKE_DIR} COMPONENT dev)
file(RELATIVE_PATH TWIP_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(cmake/twip.pc.in ${PROJECT_BINARY_DIR}/twip.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/twip.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT dev)
include(cmake/twip_cpack.cmake)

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
  # The viewer and report.html in a real browser (web/tests/, docs/viewer.md "Tests"): Debian's
  # headless chromium driven by playwright-core (web/node_modules); skipped (77) with the reason
  # where chromium cannot start. Also under sanitizers: the pages are made by the instrumented
  # twip, the browser is not instrumented.
  find_program(TWIP_NODE node REQUIRED)
  add_test(NAME browser.Viewer
           COMMAND ${TWIP_NODE} ${TWIP_WEB_DIR}/tests/viewer_browser_test.mjs $<TARGET_FILE:twip>
                   ${PROJECT_BINARY_DIR}/browser/viewer)
  set_tests_properties(browser.Viewer PROPERTIES LABELS browser SKIP_RETURN_CODE 77
                       TIMEOUT ${TWIP_TEST_TIMEOUT})
  # tools/slurm/run_study.sbatch's array-to-shard mapping and environment checks, no daemons.
  add_test(NAME slurm.ArrayTasksMapToShards
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm/array_mapping.sh ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(slurm.ArrayTasksMapToShards PROPERTIES LABELS slurm TIMEOUT 60)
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
# Not under sanitizers: benchmarks measure the optimized build, and the sanitizer stage of CI
# (.ci/sanitize) runs the tests only (the benchmarks' sources compile in the Release stage).
find_package(benchmark QUIET)
if(benchmark_FOUND AND (NOT TWIP_SANITIZE OR TWIP_SANITIZE STREQUAL "OFF"))
  file(GLOB TWIP_BENCH CONFIGURE_DEPENDS bench/*.cpp)
  # bench/raw/: MuJoCo with no twip layer, the baseline of the ratios (docs/performance.md);
  # also a process of its own, twip_raw_mujoco, for whole-process timings.
  add_library(twip_raw_mujoco_loop STATIC bench/raw/raw_mujoco.cpp)
  target_link_libraries(twip_raw_mujoco_loop PUBLIC twip_lib ${MUJOCO_LIBRARY})
  target_include_directories(twip_raw_mujoco_loop PRIVATE ${MUJOCO_INCLUDE_DIR})
  add_executable(twip_raw_mujoco bench/raw/main.cpp)
  target_link_libraries(twip_raw_mujoco PRIVATE twip_raw_mujoco_loop)
  add_executable(twip_bench ${TWIP_BENCH})
  target_link_libraries(twip_bench PRIVATE twip_lib twip_raw_mujoco_loop benchmark::benchmark
                        ${Simbody_LIBRARIES})
  # bench_simbody_builtin.cpp builds the robot from Simbody's stock elements: the -UNDEBUG rule.
  target_include_directories(twip_bench PRIVATE ${Simbody_INCLUDE_DIR})
  set_source_files_properties(bench/bench_simbody_builtin.cpp PROPERTIES COMPILE_OPTIONS "-UNDEBUG")
  target_compile_definitions(twip_bench PRIVATE
    TWIP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" TWIP_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    TWIP_CLI="$<TARGET_FILE:twip>")
  add_dependencies(twip_bench twip)
endif()

# ---------------------------------------------------------------- fuzz targets
if(TWIP_FUZZ)
  foreach(target fuzz_robot_params fuzz_experiment_file fuzz_gain_file fuzz_trajectory
                 fuzz_identification_log)
    add_executable(${target} fuzz/${target}.cpp)
    target_link_libraries(${target} PRIVATE twip_lib)
    target_compile_definitions(${target} PRIVATE TWIP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# ---------------------------------------------------------------- package tests
# The install, find_package(twip) and pkg-config from a downstream project (examples/cmake,
# built in-tree too for comparison), pip and the wheel, the Debian packages (label package;
# docs/packaging.md). Not under sanitizers: their consumers are uninstrumented.
if(BUILD_TESTING AND (NOT TWIP_SANITIZE OR TWIP_SANITIZE STREQUAL "OFF"))
  include(cmake/twip_package_tests.cmake)
endif()

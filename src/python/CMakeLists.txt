# The Python module `twip`: the compiled extension twip._twip (these sources) plus the pure
# Python package in twip/, assembled in build/python/twip/ and installed by `cmake --install`.
# Debian's /usr/bin/python3 (its numpy, scipy, pytest, matplotlib) unless given: never a pyenv
# python3 found first on PATH. `pip install .` (setup.py) passes the interpreter it runs under.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the twip module is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(TWIP_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/twip)
file(GLOB TWIP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no LTO (a slow link for no measured gain; the loops are in libtwip.a).
pybind11_add_module(twip_python_module NO_EXTRAS ${TWIP_PYTHON_SOURCES})
set_target_properties(twip_python_module PROPERTIES
  OUTPUT_NAME _twip LIBRARY_OUTPUT_DIRECTORY ${TWIP_PYTHON_DIR})
target_link_libraries(twip_python_module PRIVATE twip_lib nlohmann_json::nlohmann_json)
target_compile_options(twip_python_module PRIVATE -Wall -Wextra)

# The pure Python part, copied at configure time (an edit re-runs the configure step).
file(GLOB TWIP_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/twip/*.py)
foreach(file ${TWIP_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${TWIP_PYTHON_DIR}/${name} COPYONLY)
endforeach()

# Debian's python3 reads <prefix>/lib/python3.X/dist-packages (/usr/local by default).
set(TWIP_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Install directory of the twip package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS twip_python_module LIBRARY DESTINATION ${TWIP_PYTHON_INSTALL_DIR}/twip
        COMPONENT runtime)
install(FILES ${TWIP_PYTHON_FILES} DESTINATION ${TWIP_PYTHON_INSTALL_DIR}/twip COMPONENT runtime)

if(BUILD_TESTING)
  # The pytest suite: one ctest entry per tests/python/test_*.py file (they run in parallel).
  set(_twip_pytest_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "TWIP_CLI=$<TARGET_FILE:twip>"
    "TWIP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "MPLBACKEND=Agg")
  file(GLOB TWIP_PYTHON_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(test_file ${TWIP_PYTHON_TESTS})
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python_${name} PROPERTIES
      ENVIRONMENT "${_twip_pytest_env}" TIMEOUT ${TWIP_TEST_TIMEOUT})
  endforeach()
endif()

# ctest entries of the package routes (label package; docs/packaging.md), included by
# CMakeLists.txt with BUILD_TESTING and without sanitizers.
add_executable(twip_example_balance examples/cmake/balance.cpp)  # the in-tree twin
target_link_libraries(twip_example_balance PRIVATE twip::twip)
add_test(NAME package.InstallRunsAndBuildsTheDownstreamExample
         COMMAND ${PROJECT_SOURCE_DIR}/tests/package/install_and_downstream.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:twip_example_balance> ${PROJECT_VERSION})
set_tests_properties(package.InstallRunsAndBuildsTheDownstreamExample PROPERTIES
  LABELS package TIMEOUT ${TWIP_TEST_TIMEOUT})
if(TWIP_PYTHON)
  # pip builds in SOURCE/build-pip (one at a time: RESOURCE_LOCK).
  add_test(NAME package.PipInstallInAVenvAndWheel
           COMMAND ${PROJECT_SOURCE_DIR}/tests/package/pip_venv.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(package.PipInstallInAVenvAndWheel PROPERTIES
    LABELS package SKIP_RETURN_CODE 77 TIMEOUT 1500 RESOURCE_LOCK build-pip)
endif()
add_test(NAME package.DebianPackagesInstallAndRun
         COMMAND ${PROJECT_SOURCE_DIR}/tests/package/deb.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package.DebianPackagesInstallAndRun PROPERTIES
  LABELS package SKIP_RETURN_CODE 77 TIMEOUT ${TWIP_TEST_TIMEOUT})

# A downstream project of an installed twip (docs/packaging.md):
#   cmake -S examples/cmake -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example && build-example/balance
cmake_minimum_required(VERSION 3.20)
project(twip_balance_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(twip 0.1 REQUIRED)  # twipConfig.cmake: the imported target twip::twip
message(STATUS "twip ${twip_VERSION} (${twip_FULL_VERSION}) from ${twip_DIR}")

add_executable(balance balance.cpp)
target_link_libraries(balance PRIVATE twip::twip)

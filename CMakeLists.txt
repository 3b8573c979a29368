cmake_minimum_required(VERSION 3.25)
project(tdoa VERSION 0.1.0 DESCRIPTION "Certified anchor-free TDOA self-calibration" LANGUAGES CXX)

option(TDOA_BUILD_APPS "Build the tdoa command-line tool" ON)
option(TDOA_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(TDOA_WERROR "Treat compiler warnings as errors" OFF)
option(TDOA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUILD_SHARED_LIBS "Build tdoa as a shared library" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache makes rebuilds cheap on the 2-core machines we develop and test on.
find_program(TDOA_CCACHE ccache)
if(TDOA_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TDOA_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(TdoaWarnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB 2021 REQUIRED)
# CGAL is used header-only: its interval arithmetic in the certificates, which set
# -frounding-math on their own files (src/CMakeLists.txt), and its exact number type with square
# roots (CORE::Expr, on GMP and MPFR) for their fallback; linking CGAL::CGAL would impose the
# flag on all.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)

add_subdirectory(src)

if(TDOA_BUILD_APPS)
  find_package(CLI11 2.1 REQUIRED)
  add_subdirectory(apps)
endif()

if(TDOA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(TdoaInstall)

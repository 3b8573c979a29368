find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(tdoa_tests
  test_support.h
  text_test.cc
  instance_csv_test.cc
  instance_json_test.cc
  result_io_test.cc
  gauge_test.cc
  verify_test.cc
  compare_test.cc
  simulate_test.cc
  fuzz_parsers_test.cc
  search_test.cc
  receiver_order_test.cc
  clusters_test.cc
  band_linear_test.cc
  sender_search_test.cc
  aperture_test.cc
  refine_test.cc
  far_field_test.cc
  far_field_calibration_test.cc
  minimal_test.cc
)
# Evaluates certificates in interval arithmetic, which needs the rounding mode honoured.
set_source_files_properties(band_linear_test.cc PROPERTIES COMPILE_OPTIONS "-frounding-math")
# Tests may reach the library's internal helpers (src/) as well as its public API.
target_include_directories(tdoa_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tdoa_tests PRIVATE tdoa::tdoa GTest::gtest_main tdoa_warnings)
target_compile_definitions(tdoa_tests PRIVATE TDOA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# The soundness sweep gives each search a wall-clock budget and asserts that most finish: it runs
# alone, so that tests beside it (under -j2, and slower still when sanitized) cannot eat its budget.
set(timed_tests "ReceiverSearch.AlwaysEnclosesTheTruth")
gtest_discover_tests(tdoa_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${timed_tests}" PROPERTIES LABELS unit)
gtest_discover_tests(tdoa_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${timed_tests}"
                     PROPERTIES LABELS unit RUN_SERIAL TRUE)

if(TDOA_BUILD_APPS)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:tdoa_cli>
                                 ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad)
  set_tests_properties(cli PROPERTIES LABELS cli)
endif()

# Installs this build into a scratch prefix, moves it (the package must be relocatable), then
# configures, builds and runs a consumer project that uses find_package(tdoa).
if(NOT TDOA_SANITIZE)
  add_test(NAME consumer COMMAND ${CMAKE_COMMAND}
    -DTDOA_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DSCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_scratch
    -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer PROPERTIES LABELS package TIMEOUT 600)
endif()

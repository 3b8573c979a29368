add_library(tdoa
  model/errors.cc
  model/instance.cc
  model/gauge.cc
  io/text.cc
  io/text_file.cc
  io/json_util.cc
  io/instance_checks.cc
  io/instance_csv.cc
  io/instance_json.cc
  io/instance_files.cc
  io/result_json.cc
  check/verify.cc
  check/compare.cc
  simulate/simulate.cc
  refine/refine.cc
  search/engine.cc
  search/search_side.cc
  search/band_test.cc
  search/band_certificate.cc
  search/band_exact.cc
  search/band_contractor.cc
  search/band_receiver_side.cc
  search/band_smear.cc
  search/pair_bounds.cc
  search/ring_test.cc
  search/ring_certificate.cc
  search/ring_exact.cc
  search/ring_side.cc
  search/clusters.cc
  search/search.cc
  search/search_report.cc
  search/time_shift.cc
  search/receiver_order.cc
  search/best_fit.cc
  far_field/factorization.cc
  far_field/metric.cc
  far_field/direction_fit.cc
  far_field/problem.cc
  far_field/cost.cc
  far_field/refine_common.cc
  far_field/refine_lm.cc
  far_field/refine_alternating.cc
  far_field/calibration.cc
  minimal/offset_polynomial.cc
  minimal/rank_constraints.cc
  minimal/lower_dimension_toa.cc
  minimal/linearized_offset_solver.cc
  minimal/polish.cc
  minimal/distance_constraints.cc
  minimal/action_matrix.cc
  minimal/line_receivers_plane_senders_4r3s.cc
  minimal/line_receivers_plane_senders_5r2s.cc
  minimal/plane_receivers_space_senders_7r4s.cc
  minimal/plane_receivers_space_senders_9r3s.cc
  minimal/plane_receivers_space_senders_6r5s.cc
  minimal/plane_receivers_line_senders_5r3s.cc
  minimal/plane_receivers_line_senders_4r4s.cc
  minimal/plane_receivers_line_senders_3r5s.cc
  minimal/space_receivers_plane_senders_5r6s.cc
  minimal/minimal_cases.cc
)
# Interval arithmetic switches the rounding mode: the compiler must not fold across it.
set_source_files_properties(search/band_certificate.cc search/band_contractor.cc search/ring_certificate.cc PROPERTIES COMPILE_OPTIONS "-frounding-math")
add_library(tdoa::tdoa ALIAS tdoa)

target_include_directories(tdoa
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(tdoa PUBLIC cxx_std_20)
target_compile_definitions(tdoa PRIVATE TDOA_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(tdoa
  PUBLIC Eigen3::Eigen
  PRIVATE TBB::tbb
  # The certificates' exact fallback (CORE::Expr: band_exact.cc, ring_exact.cc).
  PRIVATE gmp mpfr
  # Header-only and used only inside the library: not part of the installed interface.
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:tdoa_warnings>)
set_target_properties(tdoa PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

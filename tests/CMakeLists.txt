# One test program per stage, registered with CTest. Tests that need the measured captures
# read them from ../shared/data (or $NLOS_SHARED_DATA) and skip with a message if absent.
find_package(GTest REQUIRED)
include(GoogleTest)

set(NLOS_TESTS
  test_readers
  test_writers
  test_preprocess
  test_resampling
  test_lct_psf
  test_fft3d
  test_lct
  test_wiener_gcv
  test_fk
  test_cli
  test_cli_sbl
  test_cli_evaluation
  test_irf_model
  test_deconv
  test_decay_atoms
  test_step_atoms
  test_sbl_coupling
  test_narrow_peak_rule
  test_prior_coupling
  test_profile_alignment
  test_poisson_noise
  test_simulator
  test_metrics
  test_sbl_lct
  test_pixel_status
  test_restoration_fit
  test_volume_em
  test_sbl_runaway
  test_docs
)
foreach(name IN LISTS NLOS_TESTS)
  add_executable(${name} ${name}.cpp test_support.cpp)
  target_link_libraries(${name} PRIVATE nlos_engine GTest::gtest GTest::gtest_main ${HDF5_C_LIBRARIES})
  target_include_directories(${name} PRIVATE ${HDF5_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NLOS_EXE="$<TARGET_FILE:nlos>"
    NLOS_EVALUATE_SCENES_EXE="$<TARGET_FILE:nlos_evaluate_scenes>"
    NLOS_SUMMARISE_SCENES_EXE="$<TARGET_FILE:nlos_summarise_scenes>"
    NLOS_REPRODUCE_PAPER_EXE="$<TARGET_FILE:nlos_reproduce_paper>"
    NLOS_BENCH_EXES="$<TARGET_FILE:nlos_bench_reconstruction>|$<TARGET_FILE:nlos_bench_deconvolution>|$<TARGET_FILE:nlos_bench_gpu>")
  add_dependencies(${name} nlos nlos_evaluate_scenes nlos_summarise_scenes nlos_reproduce_paper nlos_bench_reconstruction nlos_bench_deconvolution
                   nlos_bench_gpu)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# GPU tests: every GPU stage against its CPU twin, on the Vulkan device (lavapipe in CI) with
# validation layers on. Labelled `gpu`.
set(NLOS_GPU_TESTS
  test_gpu_fft
  test_gpu_recon
  test_gpu_cli
  test_gpu_deconv
)
foreach(name IN LISTS NLOS_GPU_TESTS)
  add_executable(${name} ${name}.cpp test_support.cpp)
  target_link_libraries(${name} PRIVATE nlos_host nlos_engine GTest::gtest GTest::gtest_main ${HDF5_C_LIBRARIES})
  target_include_directories(${name} PRIVATE ${HDF5_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NLOS_EXE="$<TARGET_FILE:nlos>")
  add_dependencies(${name} nlos)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS gpu)
endforeach()

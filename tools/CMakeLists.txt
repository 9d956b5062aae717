add_executable(nlos
  nlos/main.cpp
  nlos/arguments.cpp
  nlos/cmd_info.cpp
  nlos/cmd_deconv.cpp
  nlos/cmd_metrics.cpp
  nlos/cmd_reconstruct.cpp
  nlos/cmd_devices.cpp
  nlos/cmd_simulate.cpp
  nlos/job_flags.cpp
)
target_link_libraries(nlos PRIVATE nlos_host nlos_engine)

add_executable(nlos_bench_reconstruction bench/bench_reconstruction.cpp)
target_link_libraries(nlos_bench_reconstruction PRIVATE nlos_engine)
target_compile_definitions(nlos_bench_reconstruction PRIVATE NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(nlos_reproduce_paper paper/reproduce_paper.cpp nlos/arguments.cpp)
target_include_directories(nlos_reproduce_paper PRIVATE nlos)
target_link_libraries(nlos_reproduce_paper PRIVATE nlos_engine)

add_executable(nlos_evaluate_scenes paper/evaluate_scenes.cpp nlos/arguments.cpp)
target_include_directories(nlos_evaluate_scenes PRIVATE nlos)
target_link_libraries(nlos_evaluate_scenes PRIVATE nlos_engine)
target_compile_definitions(nlos_evaluate_scenes PRIVATE NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(nlos_bench_deconvolution bench/bench_deconvolution.cpp)
target_link_libraries(nlos_bench_deconvolution PRIVATE nlos_engine)
target_compile_definitions(nlos_bench_deconvolution PRIVATE NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(nlos_bench_gpu bench/bench_gpu.cpp)
target_link_libraries(nlos_bench_gpu PRIVATE nlos_host nlos_engine)
target_compile_definitions(nlos_bench_gpu PRIVATE NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

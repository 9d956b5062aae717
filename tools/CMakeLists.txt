# The flag parser of the command-line program, shared by the benchmark and paper tools so that
# every program checks its numbers and flags the same way.
add_library(nlos_arguments STATIC nlos/arguments.cpp nlos/sbl_flags.cpp)
target_include_directories(nlos_arguments PUBLIC nlos)
target_link_libraries(nlos_arguments PUBLIC nlos_engine)

add_executable(nlos
  nlos/main.cpp
  nlos/cmd_info.cpp
  nlos/cmd_deconv.cpp
  nlos/cmd_metrics.cpp
  nlos/cmd_reconstruct.cpp
  nlos/cmd_devices.cpp
  nlos/cmd_simulate.cpp
  nlos/job_flags.cpp
)
target_link_libraries(nlos PRIVATE nlos_arguments nlos_host nlos_engine)

add_executable(nlos_bench_reconstruction bench/bench_reconstruction.cpp)
target_link_libraries(nlos_bench_reconstruction PRIVATE nlos_arguments nlos_engine)
target_compile_definitions(nlos_bench_reconstruction PRIVATE NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(nlos_reproduce_paper paper/reproduce_paper.cpp)
target_link_libraries(nlos_reproduce_paper PRIVATE nlos_arguments nlos_engine)

add_executable(nlos_evaluate_scenes paper/evaluate_scenes.cpp paper/scene_score.cpp)
target_link_libraries(nlos_evaluate_scenes PRIVATE nlos_arguments nlos_engine)
target_compile_definitions(nlos_evaluate_scenes PRIVATE NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(nlos_bench_deconvolution bench/bench_deconvolution.cpp)
target_link_libraries(nlos_bench_deconvolution PRIVATE nlos_arguments nlos_engine)
target_compile_definitions(nlos_bench_deconvolution PRIVATE NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(nlos_bench_gpu bench/bench_gpu.cpp)
target_link_libraries(nlos_bench_gpu PRIVATE nlos_arguments nlos_host nlos_engine)
target_compile_definitions(nlos_bench_gpu PRIVATE NLOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(nlos_summarise_scenes paper/summarise_scenes.cpp paper/scene_score.cpp)
target_link_libraries(nlos_summarise_scenes PRIVATE nlos_arguments nlos_engine)

add_executable(nlos
  nlos/main.cpp
  nlos/arguments.cpp
  nlos/cmd_info.cpp
  nlos/cmd_reconstruct.cpp
)
target_link_libraries(nlos PRIVATE nlos_engine)

add_executable(travel-launch main.cpp)
target_link_libraries(travel-launch PRIVATE travel_config travel_process CLI11::CLI11 spdlog::spdlog)

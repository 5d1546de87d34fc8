add_executable(travel-coordinator main.cpp)
target_link_libraries(travel-coordinator PRIVATE travel_services CLI11::CLI11)

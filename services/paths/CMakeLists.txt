add_executable(travel-paths main.cpp)
target_link_libraries(travel-paths PRIVATE travel_services)

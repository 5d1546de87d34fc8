add_executable(travel-landmarks main.cpp)
target_link_libraries(travel-landmarks PRIVATE travel_services)

add_executable(travel-alignment main.cpp)
target_link_libraries(travel-alignment PRIVATE travel_services)

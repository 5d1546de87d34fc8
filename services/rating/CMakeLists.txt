add_executable(travel-rating main.cpp)
target_link_libraries(travel-rating PRIVATE travel_services)

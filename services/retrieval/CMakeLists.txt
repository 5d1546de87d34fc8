add_executable(travel-retrieval main.cpp)
target_link_libraries(travel-retrieval PRIVATE travel_services)

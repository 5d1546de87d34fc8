add_executable(travel-grounding main.cpp)
target_link_libraries(travel-grounding PRIVATE travel_services)

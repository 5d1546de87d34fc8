add_executable(travel-evaluator main.cpp)
target_link_libraries(travel-evaluator PRIVATE travel_services)

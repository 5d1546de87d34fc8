add_executable(travel-glove-convert main.cpp)
target_link_libraries(travel-glove-convert PRIVATE travel_text)

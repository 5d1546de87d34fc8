# A worker for tests and smoke checks: replies "<name>:<request body>".
add_executable(travel-echo-worker main.cpp)
target_link_libraries(travel-echo-worker PRIVATE travel_net CLI11::CLI11 spdlog::spdlog)
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL travel_integration_tests_need
               travel-echo-worker)

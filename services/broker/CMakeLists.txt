add_executable(travel-broker main.cpp)
target_link_libraries(travel-broker PRIVATE travel_net CLI11::CLI11 spdlog::spdlog)

# Integration tests spawn this executable: build it whenever they are built. The test target is
# defined after services/, hence the deferred call.
function(travel_integration_tests_need target)
  if(TARGET travel_integration_tests)
    add_dependencies(travel_integration_tests ${target})
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL travel_integration_tests_need travel-broker)

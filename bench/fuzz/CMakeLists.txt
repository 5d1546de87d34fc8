# One libFuzzer executable per bench/fuzz/fuzz_*.cpp (configured by build.sh with -DTRAVEL_FUZZ=ON).
file(GLOB TRAVEL_FUZZ_HARNESSES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${TRAVEL_FUZZ_HARNESSES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE travel_common)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE TRAVEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
# Seed inputs from real traffic (bench/fuzz/run.sh runs it).
add_executable(travel_fuzz_seeds make_seeds.cpp)
target_link_libraries(travel_fuzz_seeds PRIVATE travel_common)
target_compile_definitions(travel_fuzz_seeds PRIVATE TRAVEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

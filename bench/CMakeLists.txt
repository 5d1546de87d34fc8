# Benchmark helpers (the scripts beside them start these).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BENCH_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_executable(travel-bench-model-server stand_in_model_server.cpp)
target_link_libraries(travel-bench-model-server PRIVATE PkgConfig::BENCH_HTTPLIB nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)

add_executable(travel-bench-write-panoramas write_panoramas.cpp)
target_link_libraries(travel-bench-write-panoramas PRIVATE travel_common ${OPENCV_imgcodecs_LIBRARY})

add_executable(travel-bench-broker-roundtrip broker_roundtrip.cpp)
target_link_libraries(travel-bench-broker-roundtrip PRIVATE travel_common CLI11::CLI11)

add_executable(travel-bench-model-calls model_calls.cpp)
target_link_libraries(travel-bench-model-calls PRIVATE travel_common CLI11::CLI11)

add_executable(travel-bench-reverie-object-probe reverie_object_probe.cpp)
target_link_libraries(travel-bench-reverie-object-probe PRIVATE travel_common CLI11::CLI11)

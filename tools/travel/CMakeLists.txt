file(GLOB TRAVEL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(travel ${TRAVEL_CLI_SOURCES})
# cpp-httplib (Debian's libcpp-httplib-dev, a compiled library) for `travel serve`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TRAVEL_CLI_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(travel PRIVATE travel_common CLI11::CLI11 PkgConfig::TRAVEL_CLI_HTTPLIB)

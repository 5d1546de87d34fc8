# One library holds the domain and the plumbing every process shares.
file(GLOB_RECURSE TRAVEL_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER TRAVEL_COMMON_SOURCES EXCLUDE REGEX "/images/image_codec_module\\.cpp$")
add_library(travel_common STATIC ${TRAVEL_COMMON_SOURCES})
target_include_directories(travel_common PUBLIC ${CMAKE_SOURCE_DIR} ${WORDNET_INCLUDE_DIR} ${OPENCV_INCLUDE_DIR})
target_link_libraries(travel_common
  PUBLIC travel_proto cppzmq Eigen3::Eigen spdlog::spdlog nlohmann_json::nlohmann_json
         yaml-cpp CURL::libcurl SQLite::SQLite3 ${OPENCV_core_LIBRARY} ${OPENCV_imgproc_LIBRARY} ${WORDNET_LIBRARY}
         Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(travel_common PRIVATE TRAVEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Image files (common/images/image_files.hpp): imgcodecs lives in a module loaded on first use,
# beside the executables, so that processes which never touch an image do not load it.
add_library(travel-image-codec MODULE images/image_codec_module.cpp)
set_target_properties(travel-image-codec PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                                                    CXX_VISIBILITY_PRESET hidden)
target_include_directories(travel-image-codec PRIVATE ${CMAKE_SOURCE_DIR} ${OPENCV_INCLUDE_DIR})
target_link_libraries(travel-image-codec PRIVATE ${OPENCV_core_LIBRARY} ${OPENCV_imgcodecs_LIBRARY})
add_dependencies(travel_common travel-image-codec)

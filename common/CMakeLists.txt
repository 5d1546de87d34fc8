# One library per layer, each a folder of common/, lowest first. A layer names the layers it
# builds on (DEPENDS) and its outside libraries; a file of a layer may include headers of its
# own folder and of the layers it depends on, directly or not, and nothing else: the check
# below fails the build on any other include (cmake/check_layers.cmake).
#
#   core      errors, files, hashing, caches, progress
#   domain    the vocabulary: viewpoints, paths, episodes, goals, grounding, hypotheses, and
#             what comes back: episode results, path metrics, model-call counts, run summaries
#   env       the world: navigation graphs, observations, R2R episode files, the data root
#   metrics   path metrics (nDTW, SPL, ...)
#   images    image files and panorama views
#   model_client  the model-server client: HTTP, retries, reply cache, usage counters
#   text      tokens, lemmas, word vectors, phrase matching, the embedded landmark extractor
#   method    the TRAVEL method: hypotheses, Pano2Land, combined ranking, length prior
#   config    the run configuration (configs/*.yaml)
#   backends  the stage backends, embedded and model-served, and their factory
#   pipeline  one episode's flow and the stages as functions; run options
#   eval      summaries, predictions, report files
#   report    the HTML report and its plots
#   net       the transport: broker, workers, clients, CURVE
#   process   spawning and supervising processes
#   services  the coordinator, the evaluator, the stage workers and their codec
#   run       a run's life: in this process or through the coordinator, its driver and sharing
set(TRAVEL_LAYER_TABLE "")

function(travel_layer name)
  cmake_parse_arguments(LAYER "" "" "DEPENDS;PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/images/image_codec_module\\.cpp$")
  set(closure ${LAYER_DEPENDS})
  foreach(dep ${LAYER_DEPENDS})
    get_property(below GLOBAL PROPERTY TRAVEL_LAYER_CLOSURE_${dep})
    list(APPEND closure ${below})
  endforeach()
  list(REMOVE_DUPLICATES closure)
  set_property(GLOBAL PROPERTY TRAVEL_LAYER_CLOSURE_${name} ${closure})
  list(JOIN closure "," allowed)
  set(TRAVEL_LAYER_TABLE "${TRAVEL_LAYER_TABLE}@${name}=${allowed}" PARENT_SCOPE)
  list(TRANSFORM LAYER_DEPENDS PREPEND travel_)
  if(sources)
    add_library(travel_${name} STATIC ${sources})
    target_include_directories(travel_${name} PUBLIC ${CMAKE_SOURCE_DIR})
    target_link_libraries(travel_${name} PUBLIC ${LAYER_DEPENDS} ${LAYER_PUBLIC} PRIVATE ${LAYER_PRIVATE})
    add_dependencies(travel_${name} travel_layers_checked)
  else()
    add_library(travel_${name} INTERFACE)
    target_include_directories(travel_${name} INTERFACE ${CMAKE_SOURCE_DIR})
    target_link_libraries(travel_${name} INTERFACE ${LAYER_DEPENDS} ${LAYER_PUBLIC})
  endif()
endfunction()

travel_layer(core PUBLIC nlohmann_json::nlohmann_json Threads::Threads PRIVATE spdlog::spdlog)
travel_layer(domain)
travel_layer(env DEPENDS core domain PUBLIC Eigen3::Eigen)
travel_layer(metrics DEPENDS env)
travel_layer(images DEPENDS core PUBLIC ${OPENCV_core_LIBRARY} ${OPENCV_imgproc_LIBRARY} PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(travel_images PUBLIC ${OPENCV_INCLUDE_DIR})
travel_layer(model_client DEPENDS core domain images
             PUBLIC Eigen3::Eigen yaml-cpp SQLite::SQLite3 PRIVATE CURL::libcurl spdlog::spdlog)
travel_layer(text DEPENDS env PRIVATE ${WORDNET_LIBRARY})
target_include_directories(travel_text PRIVATE ${WORDNET_INCLUDE_DIR})
travel_layer(method DEPENDS env)
travel_layer(config DEPENDS env method PUBLIC yaml-cpp)
target_compile_definitions(travel_config PRIVATE TRAVEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
travel_layer(backends DEPENDS config model_client text method PRIVATE spdlog::spdlog)
travel_layer(pipeline DEPENDS backends metrics)
travel_layer(eval DEPENDS pipeline PRIVATE spdlog::spdlog)
travel_layer(report DEPENDS eval images)
travel_layer(net DEPENDS core PUBLIC travel_proto cppzmq CLI11::CLI11 PRIVATE spdlog::spdlog)
travel_layer(process DEPENDS core PRIVATE spdlog::spdlog)
travel_layer(services DEPENDS eval net PUBLIC spdlog::spdlog)
travel_layer(run DEPENDS services process PRIVATE spdlog::spdlog)

# Every layer of the pipeline, for the executables that use most of them (the CLI, tests).
add_library(travel_common INTERFACE)
target_link_libraries(travel_common INTERFACE travel_run travel_services travel_report travel_process spdlog::spdlog)

# The include check, before any layer compiles.
file(GLOB_RECURSE TRAVEL_LAYER_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.inl)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers.checked
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DLAYERS=${TRAVEL_LAYER_TABLE}
          -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/layers.checked
  DEPENDS ${TRAVEL_LAYER_FILES} ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking that no layer of common/ includes a layer above it"
  VERBATIM)
add_custom_target(travel_layers_checked DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers.checked)
set(TRAVEL_LAYER_TABLE "${TRAVEL_LAYER_TABLE}" PARENT_SCOPE)  # for the check's test

# Image files (common/images/image_files.hpp): imgcodecs lives in a module loaded on first use,
# beside the executables, so that processes which never touch an image do not load it.
add_library(travel-image-codec MODULE images/image_codec_module.cpp)
set_target_properties(travel-image-codec PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                                                    CXX_VISIBILITY_PRESET hidden)
target_include_directories(travel-image-codec PRIVATE ${CMAKE_SOURCE_DIR} ${OPENCV_INCLUDE_DIR})
target_link_libraries(travel-image-codec PRIVATE ${OPENCV_core_LIBRARY} ${OPENCV_imgcodecs_LIBRARY})
add_dependencies(travel_images travel-image-codec)

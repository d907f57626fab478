# HDTM/FDM (issue 5): the head-pose datagram codec, the pose geometry, the pipeline on real photos
# shipped by Debian packages (python3-skimage, python-matplotlib-data, opencv-doc), capture from an
# image sequence and the UDP input on loopback.
eyecontact_test(test_vision
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_head_datagram.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_head_pose.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_vision_photos.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_vision_io.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_camera_stream.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_head_truth.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_forehead_gaze.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_model_paths.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_vision_recall.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_media.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_rendered_head.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_pose_regressor.cpp
  DEPENDS eyecontact::vision eyecontact::sim opencv_imgcodecs opencv_videoio
  TIMEOUT 300)
# A media plugin with another ABI number, which test_media's loader test must refuse.
add_library(test_media_wrong_abi MODULE ${CMAKE_CURRENT_SOURCE_DIR}/wrong_abi_media.cpp)
target_link_libraries(test_media_wrong_abi PRIVATE eyecontact_options opencv_core)
target_include_directories(test_media_wrong_abi PRIVATE ${PROJECT_SOURCE_DIR}/include)
add_dependencies(test_vision test_media_wrong_abi)
target_compile_definitions(test_vision PRIVATE
  EYECONTACT_WRONG_ABI_PLUGIN="$<TARGET_FILE:test_media_wrong_abi>")

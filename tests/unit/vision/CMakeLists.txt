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
  DEPENDS eyecontact::vision
  TIMEOUT 300)

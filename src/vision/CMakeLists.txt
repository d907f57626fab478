# vision (HDTM, FDM; issue 5): camera capture, face detection (BlazeFace ONNX through OpenCV dnn,
# Haar/LBP cascades), dlib 68 landmarks, head pose by solvePnP on a generic face, the head
# tracker, the frontal-face detector, the UDP head-pose input and the ArUco ground-truth tool.
# GLOBAL: the imported OpenCV targets travel with eyecontact::vision to apps and tests.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio dnn objdetect calib3d
             aruco GLOBAL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(DLIB REQUIRED dlib-1)

# The head-pose datagram codec has no OpenCV in it: the fuzz preset builds only this.
add_library(eyecontact_vision_codec STATIC ${CMAKE_CURRENT_SOURCE_DIR}/head_datagram.cpp)
target_include_directories(eyecontact_vision_codec PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(eyecontact_vision_codec PUBLIC eyecontact_options eyecontact::core)
add_library(eyecontact::vision_codec ALIAS eyecontact_vision_codec)

eyecontact_module(vision
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/face_detector.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/landmarks.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/head_pose.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/pose_regressor.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/face_analyzer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/head_tracker.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/frontal_face.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/camera_capture.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/camera_sources.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/forehead_gaze_source.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/udp_head_source.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/head_truth.cpp
  DEPENDS eyecontact::core eyecontact::vision_codec eyecontact::media
    opencv_core opencv_imgproc opencv_dnn opencv_objdetect opencv_calib3d opencv_aruco)
# dlib-1.pc lists BLAS, LAPACK, libjpeg, libpng as file paths (LDFLAGS_OTHER); as link items
# they land after the objects that need them.
target_link_libraries(eyecontact_vision PRIVATE ${DLIB_LINK_LIBRARIES} ${DLIB_LDFLAGS_OTHER})
# Relative model paths are also looked up in the installed data folder (<prefix>/share/eyecontact,
# found relative to the running executable, so the DEB's /usr and a /usr/local install both work,
# and the configured prefix's) and in the source tree (tools/fetch-models puts them there).
include(GNUInstallDirs)
file(RELATIVE_PATH _ec_datadir_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/face_detector.cpp PROPERTIES
  COMPILE_DEFINITIONS "EYECONTACT_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";EYECONTACT_DATADIR_FROM_BINDIR=\"${_ec_datadir_from_bindir}\";EYECONTACT_INSTALL_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}\"")

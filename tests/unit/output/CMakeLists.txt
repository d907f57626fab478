# output (EBM, speech; issue 6): the pure parts (blink, animator, renderer) and the threaded
# shells (EyeDisplay, Speaker) with real OpenCV images and real espeak-ng audio.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
eyecontact_test(test_output
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_blink_animation.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_eye_renderer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_output_config.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_eye_display.cpp
  DEPENDS eyecontact::output ${OpenCV_LIBS})
# Its own binary: it replaces the global operator new.
eyecontact_test(test_output_no_alloc
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_eye_renderer_no_alloc.cpp
  DEPENDS eyecontact::output ${OpenCV_LIBS})
# GCC sees our operator delete free()ing what the (replaced) operator new malloc()ed.
target_compile_options(test_output_no_alloc PRIVATE -Wno-mismatched-new-delete)
eyecontact_test(test_output_threaded
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/test_eye_display_thread.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test_speaker.cpp
  DEPENDS eyecontact::output ${OpenCV_LIBS}
  LABELS threaded
  TIMEOUT 300)

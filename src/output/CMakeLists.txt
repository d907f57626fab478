# output (EBM, speech; paper §4.3): the CG eye renderer, its blink and display thread, and the
# reference-term speaker (espeak-ng, WAV files, ALSA playback). OpenCV's imported targets keep
# its headers SYSTEM (no C++20 enum warnings under -Werror).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
eyecontact_module(output
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/blink_animation.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/eye_renderer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/eye_animator.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/eye_display.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/wav.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/speaker.cpp
  DEPENDS eyecontact::core eyecontact::media opencv_core opencv_imgproc PkgConfig::ESPEAK PkgConfig::ALSA)

# media: OpenCV's video input/output, image files and windows (videoio, imgcodecs, highgui) in the
# plugin eyecontact-media.so, which the program loads the first time it needs one of them
# (include/eyecontact/media/media.hpp says why). The module library eyecontact::media is the
# loader; it links OpenCV's core only.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui)
include(GNUInstallDirs)

add_library(eyecontact_media_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/opencv_media.cpp)
target_include_directories(eyecontact_media_plugin PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(eyecontact_media_plugin PRIVATE eyecontact_options
  opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_highgui)
# Only the entry point is exported; the build tree keeps the installed layout's name.
set_target_properties(eyecontact_media_plugin PROPERTIES
  PREFIX "" OUTPUT_NAME eyecontact-media
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/eyecontact)
target_link_options(eyecontact_media_plugin PRIVATE -Wl,--no-undefined)
install(TARGETS eyecontact_media_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/eyecontact)

eyecontact_module(media
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/loader.cpp
  DEPENDS eyecontact::core opencv_core ${CMAKE_DL_LIBS})
# Whatever links the loader builds after the plugin, so a test or a binary finds it in the tree.
add_dependencies(eyecontact_media eyecontact_media_plugin)
file(RELATIVE_PATH _ec_libdir_from_bindir ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/eyecontact)
target_compile_definitions(eyecontact_media PRIVATE
  EYECONTACT_MEDIA_FROM_BINDIR="${_ec_libdir_from_bindir}"
  EYECONTACT_MEDIA_BUILD_PATH="$<TARGET_FILE:eyecontact_media_plugin>"
  EYECONTACT_MEDIA_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/eyecontact/eyecontact-media.so")

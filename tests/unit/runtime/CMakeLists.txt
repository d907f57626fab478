eyecontact_test(test_runtime
  SOURCES test_tick_loop.cpp test_session.cpp test_systemd_notify.cpp test_realtime.cpp
  DEPENDS eyecontact::runtime nlohmann_json::nlohmann_json)
eyecontact_test(test_runtime_threaded
  SOURCES test_pipeline.cpp
  DEPENDS eyecontact::runtime
  LABELS threaded)
# The robot's FDM thread through RobotRig, on real photos. Not `threaded`: OpenCV's TBB workers
# and GDAL synchronise in uninstrumented code, which ThreadSanitizer reports as races in
# libopencv_dnn and a lock-order inversion in libgdal (with those suppressed it reports nothing).
eyecontact_test(test_runtime_fdm
  SOURCES test_robot_rig.cpp
  DEPENDS eyecontact::runtime opencv_imgcodecs)
# Its own binary: it replaces the global operator new.
eyecontact_test(test_no_alloc
  SOURCES test_no_alloc.cpp
  DEPENDS eyecontact::runtime)
# GCC sees our operator delete free()ing what the (replaced) operator new malloc()ed.
target_compile_options(test_no_alloc PRIVATE -Wno-mismatched-new-delete)

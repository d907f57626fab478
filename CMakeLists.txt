cmake_minimum_required(VERSION 3.25)
project(eyecontact VERSION 0.1.0 LANGUAGES CXX)

# eyecontact: a real-time daemon that makes eye contact with a person proactively.
# One library per module; folders under src/ and include/eyecontact/ mirror them.
# Floors run one way: core <- devices, tracking, media <- vision, output <- behaviour <- runtime
# <- sim <- apps. The runtime knows the robot only; the simulated lab (sim) plugs in behind its Rig seam.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EYECONTACT_WERROR "Treat compiler warnings as errors" OFF)
option(EYECONTACT_TESTS "Build the tests" ON)
option(EYECONTACT_BENCH "Build the benchmarks" ON)
option(EYECONTACT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# OFF: a robot-only eyecontactd (no --sim, no virtual participant, no emulators linked) and
# nothing else: no operator tool, tests or benchmarks (they use the simulation).
option(EYECONTACT_SIM "Build the simulated lab (eyecontactd --sim, the operator tool, the tests)" ON)
if(NOT EYECONTACT_SIM)
  set(EYECONTACT_TESTS OFF)
  set(EYECONTACT_BENCH OFF)
endif()
set(EYECONTACT_SANITIZE "" CACHE STRING "Sanitizers: '', 'address,undefined' or 'thread'")

# ccache, when installed (tools/install-deps installs it): the build trees of one checkout share
# its cache (paths taken relative to the checkout, the build folder not hashed), so the robot-only
# tree (preset robot) compiles little of what the release tree compiled already.
option(EYECONTACT_CCACHE "Compile through ccache when it is installed" ON)
if(EYECONTACT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(EYECONTACT_CCACHE_PROGRAM ccache)
  find_program(EYECONTACT_ENV_PROGRAM env)
  if(EYECONTACT_CCACHE_PROGRAM AND EYECONTACT_ENV_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${EYECONTACT_ENV_PROGRAM} CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
        CCACHE_NOHASHDIR=true ${EYECONTACT_CCACHE_PROGRAM})
  endif()
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# Project-wide compile options, carried by one interface target every module links.
add_library(eyecontact_options INTERFACE)
target_compile_options(eyecontact_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wimplicit-fallthrough)
if(EYECONTACT_WERROR)
  target_compile_options(eyecontact_options INTERFACE -Werror)
endif()
if(EYECONTACT_SANITIZE)
  target_compile_options(eyecontact_options INTERFACE
    -fsanitize=${EYECONTACT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(eyecontact_options INTERFACE -fsanitize=${EYECONTACT_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 with the sanitizers' instrumentation at -O1 reports -Wmaybe-uninitialized inside
    # libstdc++ (std::function in std::regex's state table) where nothing is uninitialised; the
    # release build (-O2, no instrumentation) keeps the warning, so real cases are still caught.
    target_compile_options(eyecontact_options INTERFACE -Wno-maybe-uninitialized)
  endif()
  if(EYECONTACT_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 warns that TSan does not model std::atomic_thread_fence, which Boost.Asio uses;
    # the fences sit beside real atomics there, so the warning is noise, not a race.
    target_compile_options(eyecontact_options INTERFACE -Wno-tsan)
  endif()
endif()

include(cmake/EyecontactModule.cmake)

add_subdirectory(src)

if(EYECONTACT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(EYECONTACT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installation (docs/operations.md, "Installing"): binaries, the review tool and its Python
# package, their manual pages, /etc/eyecontact (the robot config and the per-run session.env),
# the systemd unit, its user and the udev rules, the BlazeFace model when tools/fetch-models has
# fetched it. `cpack` (or `cmake --build … --target package`) makes the DEB from the same rules
# (cmake/Packaging.cmake).
include(GNUInstallDirs)
install(TARGETS eyecontactd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET eyecontact)
  install(TARGETS eyecontact RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# The manual pages, as written (docs/man/); the DEB gzips them (cmake/CompressManPages.cmake).
install(FILES docs/man/eyecontactd.8 DESTINATION ${CMAKE_INSTALL_MANDIR}/man8)
if(TARGET eyecontact)
  install(FILES docs/man/eyecontact.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/tools/eyecontact-review)
  install(FILES docs/man/eyecontact-review.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  # The review tool: a launcher in bin/ and its Python package, which the launcher finds at
  # _INSTALLED relative to its own folder (../share/eyecontact/python; with other install dirs
  # the installed launcher is a copy that names theirs).
  set(_review_python ${CMAKE_INSTALL_DATADIR}/eyecontact/python)
  install(DIRECTORY tools/eyecontact_review DESTINATION ${_review_python}
          FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
  file(RELATIVE_PATH _review_rel ${CMAKE_INSTALL_FULL_BINDIR}
       ${CMAKE_INSTALL_FULL_DATADIR}/eyecontact/python)
  if(_review_rel STREQUAL "../share/eyecontact/python")
    install(PROGRAMS tools/eyecontact-review DESTINATION ${CMAKE_INSTALL_BINDIR})
  else()
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS tools/eyecontact-review)
    file(READ tools/eyecontact-review _review_launcher)
    string(REPLACE "_INSTALLED = \"../share/eyecontact/python\""
           "_INSTALLED = \"${_review_rel}\"" _review_launcher "${_review_launcher}")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/review/eyecontact-review "${_review_launcher}")
    install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/review/eyecontact-review
            DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
# /etc/eyecontact: where it goes is decided when installing, not here (cmake/InstallConfig.cmake).
install(CODE "set(EYECONTACT_INSTALL_SYSCONFDIR \"${CMAKE_INSTALL_SYSCONFDIR}\")
set(EYECONTACT_ETC_FILES \"${PROJECT_SOURCE_DIR}/config/eyecontact.yaml;${PROJECT_SOURCE_DIR}/systemd/session.env\")")
install(SCRIPT cmake/InstallConfig.cmake)
# systemd and udev read these under the prefix /usr (Debian 12: /usr/lib and /lib are one).
install(FILES systemd/eyecontactd.service DESTINATION lib/systemd/system)
install(FILES systemd/eyecontact.sysusers.conf DESTINATION lib/sysusers.d RENAME eyecontact.conf)
install(FILES systemd/60-eyecontact.rules DESTINATION lib/udev/rules.d)
# vision.models.blazeface(_back) are relative; the unit sets EYECONTACT_MODEL_DIR to this folder's
# parent.
install(FILES models/blazeface/face_detection_front_128x128_barracuda.onnx
              models/blazeface/face_detection_back_256x256_barracuda.onnx models/blazeface/LICENSE
        DESTINATION ${CMAKE_INSTALL_DATADIR}/eyecontact/models/blazeface OPTIONAL)

include(cmake/Packaging.cmake)

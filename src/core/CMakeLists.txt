# The embedded configs: config/sim.yaml and config/eyecontact.yaml compiled into the binary, so
# `eyecontactd --sim` runs anywhere on the defaults.
set(EMBED_OUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_configs.cpp)
add_custom_command(
  OUTPUT ${EMBED_OUT}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBED_OUT}
          -DHEADER=eyecontact/core/embedded_configs.hpp -DNAMESPACE=eyecontact::embedded
          -DNAMES=kSimYaml,kRobotYaml
          -DFILES=${PROJECT_SOURCE_DIR}/config/sim.yaml,${PROJECT_SOURCE_DIR}/config/eyecontact.yaml
          "-DFROM=config/sim.yaml and config/eyecontact.yaml"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/config/sim.yaml ${PROJECT_SOURCE_DIR}/config/eyecontact.yaml
          ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding config/sim.yaml and config/eyecontact.yaml")

configure_file(version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)

eyecontact_module(core
  SOURCES
    clock.cpp config.cpp doorbell.cpp logging.cpp record.cpp record_writer.cpp service_network.cpp
    sha256.cpp random.cpp fixed_format.cpp
    ${EMBED_OUT} ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  DEPENDS Eigen3::Eigen Boost::headers spdlog::spdlog fmt::fmt yaml-cpp Threads::Threads)

# console: the operator console (docs/console.md). The request handling, the snapshot's JSON and
# the replay's timeline are deterministic (http_api, snapshot, replay); server.cpp is the thin
# shell of sockets and its thread (Boost.Beast, header-only, on Asio). The page is compiled in.
set(PAGE_OUT ${CMAKE_CURRENT_BINARY_DIR}/console_page.cpp)
add_custom_command(
  OUTPUT ${PAGE_OUT}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PAGE_OUT} -DHEADER=eyecontact/console/server.hpp
          -DNAMESPACE=eyecontact::console -DNAMES=kConsolePage
          -DFILES=${CMAKE_CURRENT_SOURCE_DIR}/page/index.html -DFROM=src/console/page/index.html
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the console's page")

eyecontact_module(console
  SOURCES http_api.cpp snapshot.cpp server.cpp replay.cpp ${PAGE_OUT}
  DEPENDS eyecontact::core eyecontact::devices eyecontact::tracking nlohmann_json::nlohmann_json
          Boost::headers Threads::Threads)

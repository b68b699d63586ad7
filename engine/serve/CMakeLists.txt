# serve: the twin as a plant behind a UDP socket (`twin serve`) and the built-in
# controllers as its peer process (`twin control`), over network/wire.h.
add_library(twin_serve serve_session.cpp control_peer.cpp real_time_thread.cpp)
target_link_libraries(twin_serve PUBLIC twin_loop nlohmann_json::nlohmann_json PRIVATE twin_warnings)

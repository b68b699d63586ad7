# network: packets, delay models, channels with reordering/rejection/loss, traces.
# Standard library and POSIX sockets (udp_socket.h) only.
add_library(twin_network
  delay_model.cpp
  channel.cpp
  channel_stats.cpp
  trace_io.cpp
  wire.cpp
  udp_socket.cpp
)
target_include_directories(twin_network PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(twin_network PUBLIC twin_core PRIVATE twin_warnings)

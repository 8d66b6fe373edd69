# dart::dds: participant factory and XML profiles, QoS per topic class, typed pub/sub, the
# Discovery Server settings (ROS_DISCOVERY_SERVER, --discovery-server) and the server itself,
# initial peers (--initial-peers, DART_INITIAL_PEERS),
# Fast DDS statistics (--statistics), DDS Security credentials (dart security), the
# Service lifecycle with its status heartbeat, the service runner, the unitree_hg CRC.
dart_library(dds
  SOURCES src/discovery.cc src/discovery_server.cc src/initial_peers.cc src/participant.cc src/qos.cc src/service.cc src/security.cc src/service_runner.cc
          src/shutdown_signal.cc src/statistics.cc src/unitree_crc.cc
  DEPS dart::core dart::idl_dart dart::idl_unitree_hg fastrtps fastcdr
  PRIVATE_DEPS tinyxml2)

<?xml version="1.0" encoding="UTF-8" ?>
<!-- dart DDS profile "udp" (participant profile dart_udp): several hosts, UDPv4 only. Builtin
     transports are off, so no shared memory: every sample crosses the network stack, which
     matters where hosts share /dev/shm without sharing a network (network namespaces,
     containers with a shared /dev/shm) and where shared memory "discovers but delivers
     nothing" (containers without one). Discovery is Fast DDS's simple (multicast) discovery
     unless ROS_DISCOVERY_SERVER or - -discovery-server names Discovery Servers, which is what
     multi-host runs without multicast use (docs/multi-host.md). The 10 s participant lease
     with an announcement every second: a host that lost its link is dropped after 10 s and
     found again within about a second of the link coming back. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dart_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="dart_udp">
      <rtps>
        <name>dart</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>dart_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>

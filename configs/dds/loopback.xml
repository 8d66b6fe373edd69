<?xml version="1.0" encoding="UTF-8" ?>
<!-- dart DDS profile "loopback" (participant profile dart_loopback): everything stays on
     127.0.0.1, so tests never touch the network and never hear other hosts. Builtin transports
     (shared memory, UDP on all interfaces) are off; one UDPv4 transport whitelisted to 127.0.0.1;
     no multicast: discovery goes to unicast initial peers on loopback (the well-known ports of
     participant ids 0..maxInitialPeersRange-1 of the domain). Tests still need their own domain
     id each: participants of one domain on this host find each other. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dart_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="dart_loopback">
      <rtps>
        <name>dart</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>dart_loopback_udp</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <!-- Unicast-only discovery: announce often so that a late joiner (dart monitor --once)
               is found within a second even when its first announcements go unanswered. -->
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>

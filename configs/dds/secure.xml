<?xml version="1.0" encoding="UTF-8" ?>
<!-- dart DDS profile "secure" (participant profile dart_secure): the "udp" profile (several
     hosts, UDPv4 only, multicast discovery; Fast DDS 2.9 serves no secure participant from a
     Discovery Server, docs/security.md) with DDS Security required: a participant of this profile is created only with an
     identity of a security folder (`dart security init DIR`; - -security DIR - -identity NAME,
     DART_SECURITY_DIR and DART_SECURITY_IDENTITY, or a hosts file's dds.security), and refuses
     to start without one rather than join the bus in clear. The property dart.security is read
     by dart (Participant::Create) and not passed on to Fast DDS; the dds.sec.* properties of the
     identity are added to this profile (docs/security.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dart_secure_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="dart_secure">
      <rtps>
        <name>dart</name>
        <propertiesPolicy>
          <properties>
            <property>
              <name>dart.security</name>
              <value>required</value>
            </property>
          </properties>
        </propertiesPolicy>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>dart_secure_udp</transport_id>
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

<?xml version="1.0" encoding="UTF-8" ?>
<!-- dart DDS profile "default" (participant profile dart_default): one host or a LAN with
     multicast. Fast DDS's builtin transports: shared memory between processes of this host and
     UDPv4 on every interface, SPDP discovery over multicast. Use: dart ... --profile default -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="dart_default">
      <rtps>
        <name>dart</name>
        <useBuiltinTransports>true</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>

<?xml version="1.0" encoding="UTF-8" ?>
<!-- dart DDS profile "discovery_server": hosts that cannot rely on multicast (most clouds,
     container overlays, several subnets) discover each other through a Fast DDS Discovery
     Server instead. Start the server once, on a host every other host can reach:
         fastdds discovery -i 0 -l 192.168.1.10 -p 11811
     (-i server id 0..255, -l the IP it listens on, -p its UDP port). Then change the <address>
     and <port> below (both profiles) to that IP and port, and run every service with
         dart serve <kind> --profile discovery_server
     Two participant profiles:
       dart_discovery_client       CLIENT: the services (the default of this file); a client
                                   learns only about endpoints it can match.
       dart_discovery_superclient  SUPER_CLIENT: dart monitor, which must see the whole graph:
                                   dart monitor --profile discovery_server#dart_discovery_superclient
     The prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 is server id 0 (the third byte is the id).
     Data still flows peer to peer over UDP; only discovery goes through the server. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="dart_discovery_client" is_default_profile="true">
      <rtps>
        <name>dart</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <participant profile_name="dart_discovery_superclient">
      <rtps>
        <name>dart</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SUPER_CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>

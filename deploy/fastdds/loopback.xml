<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS restricted to loopback: builtin transports off, one UDPv4 transport
     whitelisted to 127.0.0.1 with 4 MB socket buffers (540 KB fragments from Cyclone
     overflow the default), unicast discovery of 127.0.0.1 over 120 participant ids (Fast DDS never
     reuses a participant id within a process, so test processes need headroom;
     the default range of 4 broke discovery with 8 participants). Keep domain ids <= 230
     so the highest port (7400 + 250 d + 10 + 2 * 120) stays below 65536. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>msk_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>120</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="msk_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>msk_udp_loopback</transport_id>
        </userTransports>
        <builtin>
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

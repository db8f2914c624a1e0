<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS restricted to loopback: no multicast, unicast discovery of 127.0.0.1.
     Cyclone binds 0.0.0.0 but sends and advertises only 127.0.0.1.
     The bus adds its interop tuning (socket buffers, writer history cache) before this file. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

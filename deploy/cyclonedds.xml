<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration for the demo and the tests: loopback only, no multicast (the loopback
     interface is not multicast-capable), unicast discovery through 127.0.0.1 with enough participant
     indices for the service, the mock robot and parallel tests. Used through CYCLONEDDS_URI or passed
     to the processes with their config. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

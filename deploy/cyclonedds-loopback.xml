<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on one machine, for development, tests and the demo: the loopback interface
     only, no multicast, discovery by unicast to 127.0.0.1. Every script and test of this
     project sets CYCLONEDDS_URI to this file; nothing leaves the machine.
     Participant indices are chosen automatically; unicast discovery probes the indices up to
     MaxAutoParticipantIndex, so it must cover every process on the machine: the demo runs six
     services for each of up to 16 cranes, plus dispatch and a recorder. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>110</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

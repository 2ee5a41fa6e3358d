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
    <!-- A reliable keep-all writer holds what a reader has not acknowledged. Cyclone makes it
         wait once that passes a watermark, 30 kB at first by default, and a killed process's
         readers acknowledge nothing until its lease ends (10 s): every writer to it stood
         still that long (measured: a simulated crane frozen 10 s after its SINS was killed,
         then parked 1.36 m short). 8 MB holds several seconds of every topic of a crane, and
         bounds what a writer keeps for its slowest reader. -->
    <Internal>
      <Watermarks>
        <WhcHigh>8MB</WhcHigh>
        <WhcHighInit>8MB</WhcHighInit>
        <WhcAdaptive>false</WhcAdaptive>
      </Watermarks>
    </Internal>
  </Domain>
</CycloneDDS>

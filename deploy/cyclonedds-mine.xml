<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on a mine's network: a TEMPLATE. Copy it to /etc/monorail/cyclonedds.xml on
     each host and fill in the marked places; nothing here is used by the project's tests,
     which run on loopback only (cyclonedds-loopback.xml).
     Why unicast: mine networks are often routed, segmented rings where multicast is filtered
     or floods slow links; listing the peers makes discovery work without it.
     DDS Security is not set here but in each crane's file ([security] in
     /etc/monorail/CRANE.toml) and each tool's --security: a <Security> section here would give
     every process on the host one identity, and a dispatch console the crane's.
     docs/security.md has the credentials and the rules. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <!-- FILL IN: the interface on the crane-control network, e.g. "enp2s0". -->
        <NetworkInterface name="FILL-IN-INTERFACE"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Keep samples within one Ethernet frame on links with a small MTU. -->
      <MaxMessageSize>1400B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Room for every monorail process on one host: six per crane it serves. -->
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <!-- A tag keeps a test bench on the same network apart from production: -->
      <!-- <Tag>mine-production</Tag> -->
      <Peers>
        <!-- FILL IN: every host that runs monorail services or dispatch, this one included. -->
        <Peer address="FILL-IN-CRANE-HOST"/>
        <Peer address="FILL-IN-DISPATCH-HOST"/>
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

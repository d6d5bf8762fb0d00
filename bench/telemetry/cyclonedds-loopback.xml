<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 configuration for legbench on one machine whose loopback cannot multicast
     (Linux `lo` has no MULTICAST flag): discovery goes by unicast to 127.0.0.1 instead.
     bench/telemetry/cyclone_config.h sets CYCLONEDDS_URI to this file when the variable is unset;
     a user's own CYCLONEDDS_URI always wins (e.g. a lab network with multicast). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <!-- No multicast at all: SPDP, SEDP and data go by unicast. -->
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- Each process on a domain takes the lowest free index, i.e. its own unicast port pair;
           a peer address without a port is probed on the ports of indices 0..MaxAutoParticipantIndex.
           Up to 16 processes per domain on this machine (daemon, recorder, dashboards, tools). -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>15</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>

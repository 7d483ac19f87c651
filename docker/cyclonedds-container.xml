<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS inside the swarmnet containers (docker/compose.yaml, docs/docker.md).
  Each container has the loopback interface and one interface (eth0) on the compose project's own
  bridge network. Cyclone selects that one (autodetermine: the only non-loopback interface there is
  inside the container; this file is never used on the host) and finds the other containers by SPDP
  multicast on it, which the bridge delivers to every container on that network and nowhere else.
  Data goes unicast to each reader (AllowMulticast spdp): a container that was disconnected from the
  network and reconnected (docker network disconnect/connect) has lost its multicast group
  memberships, since its eth0 is a new interface, but still gets every sample sent to its address.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
      <!-- the bridge has no multicast router: discovery packets stay on the one link -->
      <MulticastTimeToLive>1</MulticastTimeToLive>
    </General>
    <Discovery>
      <!-- participant announcements every second (default 30 s): a late or reconnected container
           is found again within a second -->
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
  </Domain>
</CycloneDDS>

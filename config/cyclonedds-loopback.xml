<?xml version="1.0" encoding="UTF-8"?>
<!-- The shipped default: every DDS packet stays on the loopback interface. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
    </General>
    <!-- The per-UAV state topics that only some processes read get multicast groups of their own,
         which only their readers join: a packet written to several readers of them does not land
         on every process of the domain, as one to the default group (239.255.0.1) would
         (cyclonedds issue 1810). Under comms radio (the default) only monitors read them
         (docs/architecture.md, "The world as the radio"). -->
    <Partitioning>
      <NetworkPartitions>
        <NetworkPartition Name="uav_states" Address="239.255.0.2"/>
        <NetworkPartition Name="world_states" Address="239.255.0.3"/>
      </NetworkPartitions>
      <PartitionMappings>
        <PartitionMapping DCPSPartitionTopic="swarmnet.states.swarmnet_uav_state" NetworkPartition="uav_states"/>
        <PartitionMapping DCPSPartitionTopic="swarmnet.cell.*.swarmnet_uav_state" NetworkPartition="uav_states"/>
        <PartitionMapping DCPSPartitionTopic="swarmnet.world.swarmnet_world_state" NetworkPartition="world_states"/>
      </PartitionMappings>
    </Partitioning>
  </Domain>
</CycloneDDS>

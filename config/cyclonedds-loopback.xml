<?xml version="1.0" encoding="UTF-8"?>
<!-- The shipped default: every DDS packet stays on the loopback interface. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
    </General>
  </Domain>
</CycloneDDS>

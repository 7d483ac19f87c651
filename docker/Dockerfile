# The swarmnet image: built by docker/build.sh from a staged root filesystem (rootfs/) holding the
# programs, their shared libraries and loader, the scenarios and the container Cyclone config.
# No syntax directive and an empty default base: building pulls nothing. With a registry, any base
# works (--build-arg BASE=debian:12-slim): everything runs through /opt/swarmnet/lib, not the base's libc.
ARG BASE=scratch
FROM ${BASE}
COPY rootfs/ /
ENV CYCLONEDDS_URI=file:///opt/swarmnet/etc/cyclonedds.xml
WORKDIR /opt/swarmnet/bin
# The program is the first word of the command: /opt/swarmnet/bin/swarm-{world,planner,agent}.
ENTRYPOINT ["/opt/swarmnet/lib/ld.so", "--library-path", "/opt/swarmnet/lib"]
CMD ["/opt/swarmnet/bin/swarm-world", "--help"]

# Hosts tests (label hosts): the swarm across three hosts on this machine, each a network namespace
# with its own address, joined by a router namespace (tests/hosts/lib.sh: no multicast crosses it),
# every host on the DDS configuration scripts/make_dds_config.sh made there (docs/hosts.md). They
# need root (CI runs as root) and skip themselves (exit 77) without it. Each makes and deletes its
# own namespaces (swarmnet-hosts-CASE-*), also when it fails; one at a time (RESOURCE_LOCK).
foreach(case paper cut secure direct realtime)
  add_test(NAME hosts_${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_hosts.sh ${PROJECT_BINARY_DIR} ${case})
  set_tests_properties(hosts_${case} PROPERTIES LABELS hosts SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK swarmnet_hosts)
endforeach()
# docs/hosts.md's walk-through, every command of it run on two namespaced hosts.
add_test(NAME hosts_walkthrough COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_walkthrough.sh ${PROJECT_BINARY_DIR})
set_tests_properties(hosts_walkthrough PROPERTIES LABELS hosts SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK swarmnet_hosts)

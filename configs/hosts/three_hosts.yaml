# Three hosts (docs/multi-host.md walks through it): "head" runs the Discovery Server and the
# loop's single services, "gpu-a" and "gpu-b" the evaluators. Start everything from head with
#   dart launch configs/hosts/three_hosts.yaml
# Each host needs dart installed at the same path with the same configs/ (the pipeline file
# below is read on every host), its UDP ports reachable from the others, and, for the ssh hosts,
# key-based ssh from head. Every key is in docs/multi-host.md.
pipeline: pipeline/ci.yaml     # the loop (under configs/, or a path valid on every host)
set: []                        # pipeline overrides for every host, e.g. [loop.iterations=4]

dds:
  profile: udp                 # UDPv4 only: no shared memory between hosts
  # domain: 0                  # overrides the pipeline's dds.domain
  # discovery_server: "192.168.1.10:11811"   # servers run elsewhere (systemd): no discovery: below

hosts:
  - name: head
    remote: ""                 # this host: plain processes
    workdir: /var/lib/dart     # runs/<run.name>/ (the archive) is created here
    discovery: {id: 0, address: 192.168.1.10, port: 11811}
    services: [archive, trainer, generator, orchestrator]
  - name: gpu-a
    remote: "ssh -tt dart@gpu-a"   # -tt: the remote process dies with the connection
    workdir: /var/lib/dart
    services: [evaluator]
    evaluators: 2              # two evaluator processes
    workers: 8                 # eight worker threads each
  - name: gpu-b
    remote: "ssh -tt dart@gpu-b"
    workdir: /var/lib/dart
    services: [evaluator]
    evaluators: 2
    workers: 8

# One host, every service its own process, discovery through a local Discovery Server: the
# smallest hosts file, for trying `dart launch` on a workstation:
#   dart launch configs/hosts/local.yaml
pipeline: pipeline/ci.yaml
dds:
  profile: udp
hosts:
  - name: local
    discovery: {id: 0, address: 127.0.0.1, port: 11811}
    services: [archive, trainer, generator, evaluator, orchestrator]
    evaluators: 2

# The example graph: a talker publishing tabv::msgs::Ping and a listener logging it.
#   build/bin/tabv run config/examples/ping.yaml
#   build/bin/tabv run config/examples/ping.yaml --only publisher    # one process per side
#   build/bin/tabv run config/examples/ping.yaml --only subscriber
#   build/bin/tabv topic echo /ping                                  # from another terminal
graph: ping
clock: wall
components:
  - name: talker
    library: tabv_example_talker
    plugin: tabv::examples::Talker
    params:
      rate_hz: 10
      text: hello
      samples: 4
  - name: listener
    library: tabv_example_listener
    params:
      log_each: true
processes:
  - name: publisher
    components: [talker]
  - name: subscriber
    components: [listener]

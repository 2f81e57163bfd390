# edge case: every key and both remap forms
graph: edge
domain_id: 232
clock: sim
dds: {config: "<General/>"}
libraries: [., /abs, ../rel]
qos_profiles:
  fast: {reliability: best_effort, durability: transient_local, depth: 10000}
components:
  - name: a_1
    namespace: /x/y
    library: tabv_example_talker
    plugin: tabv::examples::Talker
    params: {rate_hz: 1, text: &t hi}
    params_file: params.yaml
    remap: {ping: /chatter, /x/y/ping: ~/private}
    qos: {ping: fast, pong: {reliability: reliable, depth: 1}, q: latched}
  - name: a_1
    namespace: /x
    library: lib/x.so
    remap: [{from: ping, to: /chatter}, {from: a, to: "b c"}]
processes:
  - {name: p, components: [a_1, /x/a_1]}
  - {name: q, components: []}
